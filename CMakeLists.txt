cmake_minimum_required(VERSION 3.20)
project(dca VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres REQUIRED)
# Debian ships the C and C++ NLopt configs under the same package name.
find_package(NLopt REQUIRED)
if(TARGET NLopt::nlopt_cxx)
  set(DCA_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(DCA_NLOPT_TARGET NLopt::nlopt)
endif()
find_package(SQLite3 REQUIRED)
find_package(CLI11 REQUIRED)
# Distributed studies (studies/mpi_study.hpp): optional, so that a machine
# without MPI still builds dca; `mpirun ... dca study` then says so.
option(DCA_MPI "Build distributed studies on MPI when an MPI library is found" ON)
if(DCA_MPI)
  # dca calls MPI's C API (the C++ bindings are deprecated); FindMPI needs C on.
  enable_language(C)
  find_package(MPI COMPONENTS C)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# Position-independent code everywhere: the Python module (cli/python) is a
# shared object that links the same static libraries as the dca executable,
# so both run one and the same machine code. Without semantic interposition
# -fPIC inlines as the default -fPIE does (the pair loops are unchanged).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fno-semantic-interposition DCA_HAS_NO_SEMANTIC_INTERPOSITION)
if(DCA_HAS_NO_SEMANTIC_INTERPOSITION)
  add_compile_options(-fno-semantic-interposition)
endif()
# sqrt() that never sets errno: otherwise every sqrt in a pair loop is a branch
# to libm and the loop does not vectorise. Results are unchanged (dca never
# reads errno from math functions).
add_compile_options(-fno-math-errno)
# The pair loops vectorise to the widest instructions of the machine that builds
# them (AVX-512 on the EPYC this project is measured on). Results are then
# reproducible per machine type and thread count; OFF builds portable binaries.
option(DCA_NATIVE "Compile for the building machine's CPU (-march=native)" ON)
check_cxx_compiler_flag(-march=native DCA_HAS_MARCH_NATIVE)
if(DCA_NATIVE AND DCA_HAS_MARCH_NATIVE)
  add_compile_options(-march=native)
  # GCC 12 warns inside its own avx512fintrin.h when Eigen uses AVX-512 (GCC
  # bug 105593, a false positive); the warning says nothing about dca's code.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# Sanitizers for everything built here (scripts/sanitize.sh, tests/fuzz/README.md),
# e.g. -DDCA_SANITIZE=address,undefined; empty: none.
set(DCA_SANITIZE "" CACHE STRING "Sanitizers for every target (-fsanitize=...), e.g. address,undefined")
if(DCA_SANITIZE)
  add_compile_options(-fsanitize=${DCA_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${DCA_SANITIZE})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # clang does not vectorise the instrumented "omp simd" pair loops and says so
    # per loop; and it contracts a*b+c to an FMA within expressions by default.
    # (GCC's Release build contracts too, across statements: its ISO-mode
    # default of -ffp-contract=off holds for C only, not C++, which is why
    # moving floating-point code can change a result's last bit; see
    # core/probes/tube.cpp.)
    add_compile_options(-Wno-pass-failed -ffp-contract=off)
  endif()
endif()

# Every library's headers are included as "core/...", "studies/...": from the
# source tree when building, from PREFIX/include/dca once installed.
include(GNUInstallDirs)
set(DCA_INCLUDE_DIRS $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/dca>)

add_subdirectory(core)
add_subdirectory(calibration)
add_subdirectory(db)
add_subdirectory(studies)
add_subdirectory(cli)

# The Python module (pybind11, numpy and pandas from Debian). Built for
# Debian's interpreter, the one whose python3-numpy and python3-pandas it
# uses, unless DCA_PYTHON_EXECUTABLE names another.
option(DCA_PYTHON "Build the Python module dca (needs pybind11-dev)" ON)
if(EXISTS /usr/bin/python3)
  set(DCA_PYTHON_DEFAULT /usr/bin/python3)
else()
  find_program(DCA_PYTHON_DEFAULT python3)
endif()
set(DCA_PYTHON_EXECUTABLE ${DCA_PYTHON_DEFAULT} CACHE FILEPATH "Python the module is built for")
if(DCA_PYTHON)
  set(Python_EXECUTABLE ${DCA_PYTHON_EXECUTABLE})
  find_package(Python COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND AND Python_FOUND)
    # Debian's site directory for a prefix (/usr/local/lib/python3.11/dist-packages).
    set(DCA_PYTHON_INSTALL_DIR
        lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
        CACHE STRING "Where cmake --install puts the Python package dca (relative to the prefix)")
    add_subdirectory(cli/python)
    message(STATUS "dca: Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
  else()
    message(STATUS "dca: no pybind11 or Python headers: Python module off (scripts/setup.sh)")
  endif()
endif()

# cmake --install: the dca executable, the libraries and their headers, and a
# CMake package (find_package(dca) gives dca::core, dca::scene_io,
# dca::calibration, dca::db, dca::study_plan, dca::studies; examples/cpp).
set(DCA_LIBRARIES core_headers version core scene_io calibration db study_plan studies)
foreach(lib ${DCA_LIBRARIES})
  set_target_properties(dca_${lib} PROPERTIES EXPORT_NAME ${lib})
  list(APPEND DCA_LIBRARY_TARGETS dca_${lib})
endforeach()
install(TARGETS dca RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${DCA_LIBRARY_TARGETS} EXPORT dcaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir core calibration db studies)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dca/${dir}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
set(DCA_CONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dca)
install(EXPORT dcaTargets NAMESPACE dca:: DESTINATION ${DCA_CONFIG_DIR})
set(DCA_FIND_MPI "")
if(MPI_C_FOUND)
  set(DCA_FIND_MPI "enable_language(C)\nfind_dependency(MPI COMPONENTS C)")
endif()
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/dcaConfig.cmake @ONLY CONTENT [=[
# dca's CMake package: find_package(dca) and link dca::core (the engine),
# dca::scene_io (scene JSON), dca::studies (studies and the store), ...
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(OpenMP COMPONENTS CXX)
find_dependency(nlohmann_json 3)
find_dependency(Ceres)
find_dependency(NLopt)
find_dependency(SQLite3)
@DCA_FIND_MPI@
include(${CMAKE_CURRENT_LIST_DIR}/dcaTargets.cmake)
]=])
include(CMakePackageConfigHelpers)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/dcaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/dcaConfig.cmake ${CMAKE_BINARY_DIR}/dcaConfigVersion.cmake
        DESTINATION ${DCA_CONFIG_DIR})

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

option(DCA_BUILD_BENCH "Build the Google Benchmark targets" ON)
if(DCA_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# libFuzzer targets for the scene, study and lab-CSV parsers (clang only).
option(DCA_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang and DCA_SANITIZE)" OFF)
if(DCA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
