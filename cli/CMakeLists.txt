# cli: the dca executable.
add_executable(dca main.cpp verb_run.cpp verb_calibrate.cpp verb_params.cpp verb_force_profile.cpp
               verb_bench.cpp verb_study.cpp verb_export.cpp verb_fit.cpp verb_correlations.cpp
               verb_invert.cpp verb_report.cpp verb_selftest.cpp verb_completion.cpp
               study_display.cpp)
target_include_directories(dca PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dca PRIVATE dca_studies dca_scene_io CLI11::CLI11)
target_compile_definitions(dca PRIVATE DCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The man page and the bash completion, written by the binary just linked
# (dca man, dca completion bash) from its own command table, so they list
# exactly its verbs and flags. A run that fails fails the build.
include(GNUInstallDirs)
set(DCA_MAN_PAGE ${CMAKE_BINARY_DIR}/share/man/man1/dca.1)
set(DCA_BASH_COMPLETION ${CMAKE_BINARY_DIR}/share/bash-completion/completions/dca)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/write_stdout.cmake [=[
# cmake -DDCA=... -DVERB=... -DOUT=... -P write_stdout.cmake: DCA's output for
# VERB (a ;-list of words) into OUT, replaced only once the run succeeded.
get_filename_component(dir "${OUT}" DIRECTORY)
file(MAKE_DIRECTORY "${dir}")
execute_process(COMMAND "${DCA}" ${VERB} OUTPUT_FILE "${OUT}.tmp" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  file(REMOVE "${OUT}.tmp")
  message(FATAL_ERROR "'${DCA} ${VERB}' failed (${rc})")
endif()
file(RENAME "${OUT}.tmp" "${OUT}")
]=])
add_custom_command(TARGET dca POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DDCA=$<TARGET_FILE:dca> -DVERB=man -DOUT=${DCA_MAN_PAGE}
          -P ${CMAKE_CURRENT_BINARY_DIR}/write_stdout.cmake
  COMMAND ${CMAKE_COMMAND} -DDCA=$<TARGET_FILE:dca> "-DVERB=completion;bash"
          -DOUT=${DCA_BASH_COMPLETION} -P ${CMAKE_CURRENT_BINARY_DIR}/write_stdout.cmake
  BYPRODUCTS ${DCA_MAN_PAGE} ${DCA_BASH_COMPLETION}
  COMMENT "Writing the dca man page and bash completion"
  VERBATIM)
install(FILES ${DCA_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${DCA_BASH_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
