// cnn/argmax: the class map (one uint per pixel, the first highest score), and its CPU reference.
#pragma once

#include "cnn/cnn_params.hpp"
#include "cnn/layer_support.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace semap::cnn {

class Argmax {
public:
  Argmax(gpu::Context& ctx, TensorShape shape);
  void record(gpu::CommandStream& s, TensorView scores, TensorView labels) const;

private:
  shader::PlaneParams params_{};
  gpu::TypedKernel<shader::PlaneParams> kernel_;
};

std::vector<std::uint32_t> argmax_cpu(std::span<const float> scores, TensorShape shape);

}  // namespace semap::cnn
