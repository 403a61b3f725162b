# core: the SPH engine. Links Eigen and OpenMP only, so it can be embedded anywhere.
# The git hash is read at build time (not only at configure), so every run
# record names the code that produced it; "-dirty" marks uncommitted changes.
add_custom_target(dca_version_file
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in
          -DDST=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -DVERSION=${PROJECT_VERSION}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DREPO=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(dca_core
  forces/pair_force.cpp
  probes/circle_fit.cpp
  probes/droplet_probe.cpp
  probes/sessile_probe.cpp
  probes/slip_probe.cpp
  probes/tube_probe.cpp
  pair_loops_double.cpp
  pair_loops_float.cpp
  simulation.cpp
  simulation_probes.cpp
  simulation_solids.cpp
  simulation_guards.cpp
  run.cpp
  vtk_writer.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_dependencies(dca_core dca_version_file)
target_include_directories(dca_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dca_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)

# scene_io: scene JSON <-> typed Scene, with validation by JSON path.
add_library(dca_scene_io scene_io/scene_json.cpp scene_io/overrides.cpp)
target_link_libraries(dca_scene_io PUBLIC dca_core nlohmann_json::nlohmann_json)
# The pair loops compute every force in every lane and select (cond ? f : 0);
# without this GCC refuses to speculate divisions in float and leaves the loop
# scalar. No trap handlers are installed, so results are unchanged.
set_source_files_properties(pair_loops_double.cpp pair_loops_float.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
