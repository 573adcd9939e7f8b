// cnn/eltwise: a + b or a alone, optionally followed by ReLU (the residual join), and its CPU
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
  Eltwise(gpu::Context& ctx, std::size_t count, bool add, bool relu);
  void record(gpu::CommandStream& s, TensorView a, TensorView b, TensorView out) const;

private:
  shader::EltwiseParams params_{};
  gpu::TypedKernel<shader::EltwiseParams> kernel_;
};

std::vector<float> eltwise_cpu(std::span<const float> a, std::span<const float> b, bool add, bool relu);

}  // namespace semap::cnn
