// cnn/max_pool and its CPU reference.
#pragma once

#include "cnn/cnn_params.hpp"
#include "cnn/layer_support.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"

#include <span>
#include <vector>

namespace semap::cnn {

class MaxPool {
public:
  // texels: read the input through uniform texel buffers (cnn/max_pool_texels) where the
  // device's maxTexelBufferElements allows; else, or false, through storage buffers.
  MaxPool(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, bool texels = true);
  void record(gpu::CommandStream& s, TensorView in, TensorView out) const;
  bool texels() const { return texels_; }

private:
  bool texels_;
  shader::PoolParams params_{};
  gpu::TypedKernel<shader::PoolParams> kernel_;
};

std::vector<float> max_pool_cpu(std::span<const float> in, TensorShape in_shape, const Layer& layer,
                                TensorShape out_shape);

}  // namespace semap::cnn
