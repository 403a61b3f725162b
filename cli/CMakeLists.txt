# cli: the dca executable.
add_executable(dca main.cpp verb_run.cpp verb_calibrate.cpp verb_params.cpp verb_force_profile.cpp
               verb_bench.cpp verb_study.cpp verb_export.cpp verb_fit.cpp verb_correlations.cpp
               verb_invert.cpp verb_report.cpp verb_selftest.cpp study_display.cpp)
target_include_directories(dca PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dca PRIVATE dca_studies dca_scene_io CLI11::CLI11)
target_compile_definitions(dca PRIVATE DCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
