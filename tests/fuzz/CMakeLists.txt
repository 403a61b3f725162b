# libFuzzer targets (tests/fuzz/README.md): the scene parser, the study-spec
# parser and planner, the lab CSV reader. Configured with -DDCA_FUZZ=ON by
# scripts/sanitize.sh; needs clang and a sanitizer runtime (DCA_SANITIZE), which
# provides the coverage hooks the instrumented libraries call from dca and
# dca_tests as well.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DCA_FUZZ needs clang (CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()
if(NOT DCA_SANITIZE)
  message(FATAL_ERROR "DCA_FUZZ needs DCA_SANITIZE (e.g. address,undefined)")
endif()

# Coverage feedback from the libraries the parsers live in. dca_core (the
# engine's pair loops) and dca_db are left uninstrumented: the parsers do not
# reach them (the targets link neither the engine nor dca_studies), and the
# sanitized test suite runs the engine at full speed.
foreach(lib dca_scene_io dca_study_plan dca_calibration)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

foreach(name scene study lab_csv)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scene PRIVATE dca_scene_io)
target_link_libraries(fuzz_study PRIVATE dca_study_plan dca_scene_io)
target_compile_definitions(fuzz_study PRIVATE DCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(fuzz_lab_csv PRIVATE dca_calibration)
