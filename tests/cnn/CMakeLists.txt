find_package(ONNX REQUIRED CONFIG)
find_package(Protobuf REQUIRED)
semap_add_test(test_cnn
  layers_test.cpp
  network_test.cpp
  onnx_builder.cpp
  onnx_limits_test.cpp
  onnx_model_test.cpp
  winograd_test.cpp)
target_link_libraries(test_cnn PRIVATE onnx_proto protobuf::libprotobuf)
target_compile_definitions(test_cnn PRIVATE SEMAP_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `semap segment` as a user runs it (the pass regex is what the user reads; ctest then ignores
# the exit code). The full run needs the shipped model built into semap.
add_test(NAME cli_segment_help COMMAND semap_cli segment --help)
set_tests_properties(cli_segment_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: semap segment SEQUENCE --out DIR")
add_test(NAME cli_segment_missing_model
         COMMAND semap_cli segment synth:1 --out ${CMAKE_CURRENT_BINARY_DIR}/segment_none --model /nonexistent/m.onnx)
set_tests_properties(cli_segment_missing_model PROPERTIES PASS_REGULAR_EXPRESSION "cannot open ONNX model /nonexistent/m.onnx")
if(EXISTS ${PROJECT_SOURCE_DIR}/engine/cnn/models/lowres_net.onnx)
  add_test(NAME cli_segment_synth
           COMMAND semap_cli segment synth:1 --max-frames 2 --check --out ${CMAKE_CURRENT_BINARY_DIR}/segment_check)
  set_tests_properties(cli_segment_synth PROPERTIES PASS_REGULAR_EXPRESSION "every layer matches the CPU reference")
endif()
