# Catch2 (v2) tests, registered with ctest. Every tests/test_*.cpp joins the one
# test binary; each TEST_CASE becomes a ctest entry.
find_package(Catch2 2 REQUIRED)
include(Catch)
file(GLOB DCA_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(dca_tests main.cpp ${DCA_TEST_SOURCES})
target_include_directories(dca_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dca_tests PRIVATE dca_studies dca_scene_io Catch2::Catch2)
target_compile_definitions(dca_tests PRIVATE DCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(dca_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR})

# dca bench: the --json rows carry the documented keys; bad options are refused.
add_test(NAME "CLI: dca bench --json gives rows with the documented keys"
         COMMAND dca bench --scene droplet --sizes 1000 --threads-list 1 --repeats 1
                 --min-time 0.01 --json -q)
set_tests_properties("CLI: dca bench --json gives rows with the documented keys" PROPERTIES
  PASS_REGULAR_EXPRESSION "\"bytes_per_particle\".*\"neighbours_mean\".*\"pair_evals_per_s\".*\"particle_steps_per_s\".*\"particles\".*\"scene\".*\"threads\"")
add_test(NAME "CLI: dca bench refuses an unknown precision"
         COMMAND dca bench --precision half -q)
set_tests_properties("CLI: dca bench refuses an unknown precision" PROPERTIES
  PASS_REGULAR_EXPRESSION "--precision: allowed double, float")

# The study tests start dca itself (a killed study, two processes on one store).
add_dependencies(dca_tests dca)
target_compile_definitions(dca_tests PRIVATE DCA_EXE="$<TARGET_FILE:dca>")
