find_package(ONNX REQUIRED CONFIG)
find_package(Protobuf REQUIRED)
# The benchmark builds its ONNX models with the same builder the tests use.
semap_add_benchmark(bench_cnn cnn_bench.cpp ${PROJECT_SOURCE_DIR}/tests/cnn/onnx_builder.cpp)
target_include_directories(bench_cnn PRIVATE ${PROJECT_SOURCE_DIR}/tests/cnn)
target_link_libraries(bench_cnn PRIVATE onnx_proto protobuf::libprotobuf)
target_compile_definitions(bench_cnn PRIVATE SEMAP_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
