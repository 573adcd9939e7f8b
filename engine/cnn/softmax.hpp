// cnn/softmax over channels, per pixel, and its CPU reference.
#pragma once

#include "cnn/cnn_params.hpp"
#include "cnn/layer_support.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"

#include <span>
#include <vector>

namespace semap::cnn {

class Softmax {
public:
  Softmax(gpu::Context& ctx, TensorShape shape);
  void record(gpu::CommandStream& s, TensorView in, TensorView out) const;

private:
  shader::PlaneParams params_{};
  gpu::TypedKernel<shader::PlaneParams> kernel_;
};

std::vector<float> softmax_cpu(std::span<const float> in, TensorShape shape);

}  // namespace semap::cnn
