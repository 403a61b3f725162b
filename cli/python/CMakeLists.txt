# The Python module: the package dca (dca/*.py) around the compiled dca._dca,
# laid out under build/python so that PYTHONPATH=build/python imports it, and
# installed to DCA_PYTHON_INSTALL_DIR. It links the same static libraries as
# the dca executable, so both give the same digits.
set(DCA_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/dca)
# NO_EXTRAS: no link-time optimisation, which would compile the module's code
# differently from the executable's (the libraries are shared object code).
pybind11_add_module(_dca MODULE NO_EXTRAS module.cpp)
target_link_libraries(_dca PRIVATE dca_studies dca_scene_io)
# Named in the error an interpreter without numpy gets on import.
target_compile_definitions(_dca PRIVATE DCA_BUILT_FOR_PYTHON="${Python_EXECUTABLE}")
set_target_properties(_dca PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${DCA_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
set(DCA_PYTHON_SOURCES __init__.py store.py)
foreach(f ${DCA_PYTHON_SOURCES})
  configure_file(dca/${f} ${DCA_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

install(TARGETS _dca LIBRARY DESTINATION ${DCA_PYTHON_INSTALL_DIR}/dca COMPONENT python)
list(TRANSFORM DCA_PYTHON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/dca/)
install(FILES ${DCA_PYTHON_SOURCES} DESTINATION ${DCA_PYTHON_INSTALL_DIR}/dca COMPONENT python)
