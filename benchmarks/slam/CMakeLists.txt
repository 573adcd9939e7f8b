semap_add_benchmark(bench_slam
  slam_bench.cpp
  sequences.cpp
  ${PROJECT_SOURCE_DIR}/tests/slam/synthetic_scene.cpp)
target_include_directories(bench_slam PRIVATE ${PROJECT_SOURCE_DIR}/tests/slam)
target_compile_definitions(bench_slam PRIVATE SEMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
