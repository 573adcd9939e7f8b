// A Low-Res Net as the engine runs it: a list of layers over C×H×W tensors (batch 1), with
// batch norm already folded into the convolutions and ReLUs / residual adds fused into the
// layer that produces their input where that is exact. Built from an ONNX file
// (onnx_model.hpp) or by hand; run on the CPU (model_cpu.hpp) or with Vulkan (network.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace semap::cnn {

struct TensorShape {
  std::uint32_t c = 0, h = 0, w = 0;
  std::size_t count() const { return std::size_t{c} * h * w; }
  friend bool operator==(const TensorShape&, const TensorShape&) = default;
};

enum class LayerOp {
  conv,            // k×k convolution, stride, symmetric zero padding (+ bias, residual, ReLU)
  conv_transpose,  // k×k transposed convolution, stride, padding cropped from each side
  max_pool,        // k×k max pooling, stride, padding that never wins
  add,             // element-wise a + b (+ ReLU)
  relu,            // element-wise max(a, 0) where it could not be fused
  softmax,         // over channels
};
const char* op_name(LayerOp op);

struct Layer {
  std::string name;  // the ONNX node that produced the layer's output
  LayerOp op = LayerOp::conv;
  std::vector<int> inputs;  // tensor ids: [x] or, for add / a fused residual conv, [x, residual]
  int output = -1;
  std::uint32_t kernel = 1, stride = 1, pad = 0;
  bool relu = false;  // ReLU applied to the output
  // conv: [out_c][in_c][k][k]; conv_transpose: [in_c][out_c][k][k] (ONNX layouts)
  std::vector<float> weights;
  std::vector<float> bias;  // out_c (zeros when the model has none)
};

struct Model {
  std::vector<TensorShape> tensors;
  std::vector<std::string> tensor_names;
  std::vector<Layer> layers;  // in execution order
  int input = -1;
  int output = -1;

  const TensorShape& input_shape() const { return tensors.at(static_cast<std::size_t>(input)); }
  const TensorShape& output_shape() const { return tensors.at(static_cast<std::size_t>(output)); }
  const TensorShape& shape(int tensor) const { return tensors.at(static_cast<std::size_t>(tensor)); }
  // Multiply-adds × 2 per forward pass (convolutions and transposed convolutions).
  double flops() const;
  std::size_t parameter_count() const;
};

// Output size of a k×k window sliding with stride over n inputs padded by pad on both sides.
std::uint32_t conv_out_size(std::uint32_t n, std::uint32_t kernel, std::uint32_t stride, std::uint32_t pad);
std::uint32_t conv_transpose_out_size(std::uint32_t n, std::uint32_t kernel, std::uint32_t stride,
                                      std::uint32_t pad);

}  // namespace semap::cnn
