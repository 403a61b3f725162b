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

# The git hash goes into every run record so results can be traced to code.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE DCA_GIT_HASH
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DCA_GIT_HASH)
  set(DCA_GIT_HASH "unknown")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

add_subdirectory(core)
add_subdirectory(calibration)
add_subdirectory(db)
add_subdirectory(studies)
add_subdirectory(cli)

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
