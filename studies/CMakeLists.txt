# studies: procedures that need simulations: the calibrations, study specs,
# planning (products, links, hashes), and running against the store.
# dca_study_plan: specs, planning and hashes, which read scenes but run none
# (so the spec parser's fuzz target and sanitizer tests build without the engine).
add_library(dca_study_plan study_spec.cpp planner.cpp sha256.cpp calibration_json.cpp)
target_include_directories(dca_study_plan PUBLIC ${DCA_INCLUDE_DIRS})
target_link_libraries(dca_study_plan PUBLIC dca_scene_io dca_db dca_version)
add_library(dca_studies surface_tension.cpp contact_angle.cpp study_runner.cpp tube_fits.cpp
            eta_star_inversion.cpp stability_suite.cpp mpi_study.cpp run_message.cpp
            run_execution.cpp study.cpp calibration_study.cpp inversion_study.cpp
            multi_inversion.cpp multi_inversion_study.cpp cost_model.cpp run_json.cpp)
target_link_libraries(dca_studies PUBLIC dca_study_plan dca_core dca_scene_io dca_calibration
                      dca_db OpenMP::OpenMP_CXX)
if(MPI_C_FOUND)
  target_link_libraries(dca_studies PUBLIC MPI::MPI_C)
  target_compile_definitions(dca_studies PRIVATE DCA_HAVE_MPI)
  message(STATUS "dca: distributed studies on MPI (${MPI_C_LIBRARIES})")
elseif(DCA_MPI)
  message(STATUS "dca: no MPI found: distributed studies off (install libopenmpi-dev)")
else()
  message(STATUS "dca: distributed studies off (-DDCA_MPI=OFF)")
endif()
