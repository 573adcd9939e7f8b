# Low-Res Net: ONNX import (Debian's libonnx protobuf classes), layer kernels, the network.
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED CONFIG)

semap_layer(cnn DEPENDS gpu SOURCES
  argmax.cpp
  conv2d.cpp
  conv_transpose.cpp
  eltwise.cpp
  embedded_model.cpp
  layer_support.cpp
  max_pool.cpp
  model.cpp
  network.cpp
  onnx_model.cpp
  preprocess.cpp
  softmax.cpp
  winograd.cpp)
target_link_libraries(semap_cnn PRIVATE onnx_proto protobuf::libprotobuf)

# The shipped model is embedded byte for byte (assembler .incbin) when it exists; CMake
# re-configures when it appears (CONFIGURE_DEPENDS glob) and rebuilds when it changes.
file(GLOB semap_cnn_model CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/models/lowres_net.onnx)
if(semap_cnn_model)
  # Source properties are directory-scoped: set them where the semap target lives.
  set_source_files_properties(embedded_model.cpp TARGET_DIRECTORY semap_cnn PROPERTIES
    COMPILE_DEFINITIONS "SEMAP_CNN_MODEL_FILE=\"${semap_cnn_model}\""
    OBJECT_DEPENDS ${semap_cnn_model})
  message(STATUS "semap: embedding the Low-Res Net ${semap_cnn_model}")
else()
  message(STATUS "semap: no engine/cnn/models/lowres_net.onnx; semap segment will need --model")
endif()
