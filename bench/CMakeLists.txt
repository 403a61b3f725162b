# Google Benchmark targets (built when DCA_BUILD_BENCH is ON and the benchmark
# package is found; see the top-level CMakeLists.txt). How to run: bench/README.md.
add_executable(dca_bench_engine bench_engine.cpp)
target_link_libraries(dca_bench_engine PRIVATE dca_core dca_scene_io benchmark::benchmark)
# The scene files are read from the source tree, so the binary runs from any directory.
target_compile_definitions(dca_bench_engine PRIVATE DCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
