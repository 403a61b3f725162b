# core: the SPH engine. Links Eigen and OpenMP only, so it can be embedded anywhere.
# The git hash is read at build time (not only at configure), so every run
# record names the code that produced it; "-dirty" marks uncommitted changes.
add_custom_target(dca_version_file
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in
          -DDST=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -DVERSION=${PROJECT_VERSION}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DREPO=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
# The engine's headers (scene types, parameters, kernels, cell lists) and the
# version, apart from the engine's compiled code: what reads and checks a scene
# without running it (dca_scene_io, the study planner, the parsers' fuzz
# targets and sanitizer tests) builds without the pair loops.
add_library(dca_core_headers INTERFACE)
target_include_directories(dca_core_headers INTERFACE ${DCA_INCLUDE_DIRS})
target_link_libraries(dca_core_headers INTERFACE Eigen3::Eigen)
add_library(dca_version ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_dependencies(dca_version dca_version_file)
target_link_libraries(dca_version PUBLIC dca_core_headers)

add_library(dca_core
  contact_lines.cpp
  forces/pair_force.cpp
  probes/circle_fit.cpp
  probes/droplet.cpp
  probes/droplet_probe.cpp
  probes/sessile.cpp
  probes/sessile_probe.cpp
  probes/slip.cpp
  probes/slip_probe.cpp
  probes/tube.cpp
  probes/tube_probe.cpp
  pair_loops_double.cpp
  pair_loops_float.cpp
  simulation.cpp
  simulation_probes.cpp
  simulation_solids.cpp
  simulation_guards.cpp
  wall_frame.cpp
  run.cpp
  vtk_writer.cpp)
target_link_libraries(dca_core PUBLIC dca_core_headers dca_version OpenMP::OpenMP_CXX)

# scene_io: scene JSON <-> typed Scene, with validation by JSON path.
add_library(dca_scene_io scene_io/scene_json.cpp scene_io/scene_to_json.cpp scene_io/overrides.cpp
  scene_io/scene_options.cpp scene_io/aliases.cpp)
target_link_libraries(dca_scene_io PUBLIC dca_core_headers nlohmann_json::nlohmann_json)
# The pair loops compute every force in every lane and select (cond ? f : 0);
# without this GCC refuses to speculate divisions in float and leaves the loop
# scalar. No trap handlers are installed, so results are unchanged.
set_source_files_properties(pair_loops_double.cpp pair_loops_float.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
