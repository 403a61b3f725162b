# studies: procedures that need simulations (calibrations now; sweeps, caching
# and resume with the study-manager issue).
add_library(dca_studies surface_tension.cpp contact_angle.cpp)
target_include_directories(dca_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dca_studies PUBLIC dca_core dca_calibration dca_db)
