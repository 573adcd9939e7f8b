# What the SLAM benchmark programs share: the sequences (synthetic ones from the tests' analytic
# scene), the depth-agreement check and their options, compiled once.
add_library(semap_bench_slam STATIC
  bench_options.cpp
  sequences.cpp
  depth_agreement.cpp
  ${PROJECT_SOURCE_DIR}/tests/slam/synthetic_scene.cpp)
target_link_libraries(semap_bench_slam PUBLIC semap semap_tool_options)
target_include_directories(semap_bench_slam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/slam)
target_compile_definitions(semap_bench_slam PUBLIC SEMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
semap_target_options(semap_bench_slam)

semap_add_benchmark(bench_slam slam_bench.cpp)
target_link_libraries(bench_slam PRIVATE semap_bench_slam)

# Open3D's RGB-D odometry is the comparison, not a dependency: without it (Debian: libopen3d-dev,
# config in /usr/lib/x86_64-linux-gnu/cmake/Open3D) the benchmark builds and reports ours alone.
find_package(Open3D CONFIG QUIET)
if(Open3D_FOUND)
  message(STATUS "bench_slam: comparing with Open3D ${Open3D_VERSION} RGB-D odometry")
  target_sources(bench_slam PRIVATE open3d_odometry.cpp)
  target_link_libraries(bench_slam PRIVATE Open3D::Open3D)
  target_compile_definitions(bench_slam PRIVATE SEMAP_BENCH_OPEN3D)
else()
  message(STATUS "bench_slam: Open3D not found, its RGB-D odometry is left out of the comparison")
endif()

# The ground-truth consistency check of RESULTS.md's SLAM section (a plain program).
semap_add_benchmark(bench_gt_pairs gt_pairs.cpp)
target_link_libraries(bench_gt_pairs PRIVATE semap_bench_slam)
