// cnn/eltwise (and cnn/eltwise_texels): a + b or a alone, optionally followed by ReLU (the residual join), and its CPU
// reference.
#pragma once

#include "cnn/cnn_params.hpp"
#include "cnn/layer_support.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace semap::cnn {

class Eltwise {
public:
  // texels: cnn/eltwise_texels (a and b through RGBA32F texel views, vec4 steps) where count is a
  // multiple of 4 and fits the device's texel views; the views must then be 16-byte aligned.
  Eltwise(gpu::Context& ctx, std::size_t count, bool add, bool relu, bool texels = true);
  void record(gpu::CommandStream& s, TensorView a, TensorView b, TensorView out) const;
  bool texels() const { return texels_; }

private:
  shader::EltwiseParams params_{};
  bool texels_;
  gpu::TypedKernel<shader::EltwiseParams> kernel_;
};

std::vector<float> eltwise_cpu(std::span<const float> a, std::span<const float> b, bool add, bool relu);

}  // namespace semap::cnn
