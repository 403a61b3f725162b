# studies: procedures that need simulations: the calibrations, study specs,
# planning (products, links, hashes), and running against the store.
add_library(dca_studies surface_tension.cpp contact_angle.cpp calibration_json.cpp sha256.cpp
            study_spec.cpp planner.cpp study_runner.cpp tube_fits.cpp
            eta_star_inversion.cpp stability_suite.cpp)
target_include_directories(dca_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dca_studies PUBLIC dca_core dca_scene_io dca_calibration dca_db
                      OpenMP::OpenMP_CXX)
