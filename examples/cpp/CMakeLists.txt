# A program of one's own that embeds the dca engine: built against an
# installed dca (cmake --install), found with find_package(dca).
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example && build-example/run_scene scenes/free_droplet_quick.json
cmake_minimum_required(VERSION 3.20)
project(dca_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(dca 0.1 REQUIRED)
add_executable(run_scene run_scene.cpp)
# dca::core is the engine; dca::scene_io reads scene JSON files into it.
target_link_libraries(run_scene PRIVATE dca::core dca::scene_io)
