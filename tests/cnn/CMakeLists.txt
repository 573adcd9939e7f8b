find_package(ONNX REQUIRED CONFIG)
find_package(Protobuf REQUIRED)
semap_add_test(test_cnn
  layers_test.cpp
  network_test.cpp
  onnx_builder.cpp
  onnx_model_test.cpp)
target_link_libraries(test_cnn PRIVATE onnx_proto protobuf::libprotobuf)
target_compile_definitions(test_cnn PRIVATE SEMAP_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
