// cnn/conv_transpose (cnn/conv_transpose_uniform where a block of 8 output channels' weights
// fits a uniform buffer): the network's stride-2 upsampling, and its CPU reference.
#pragma once

#include "cnn/cnn_params.hpp"
#include "cnn/layer_support.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"

#include <span>
#include <vector>

namespace semap::cnn {

class ConvTranspose {
public:
  // texels: where the uniform-weight kernel runs, read the input and the weights through uniform
  // texel buffers (cnn/conv_transpose_uniform_texels: every output block in one dispatch) if the
  // device's maxTexelBufferElements allows.
  ConvTranspose(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, bool texels = true);
  void record(gpu::CommandStream& s, TensorView in, TensorView out) const;
  bool texels() const { return texels_; }

private:
  shader::ConvParams params_{};
  std::uint32_t stride_;
  std::size_t block_bytes_;  // uniform-buffer kernel: bytes between blocks' weights; 0: storage buffer
  bool texels_;
  std::uint32_t kernel_size_ = 1;  // k of the k×k kernel (for the dispatch profile)
  gpu::Kernel kernel_;
  gpu::TypedBuffer<float> weights_, bias_;
};

// CPU reference (scatter form, double accumulation).
std::vector<float> conv_transpose_cpu(std::span<const float> in, TensorShape in_shape, const Layer& layer,
                                      TensorShape out_shape);

}  // namespace semap::cnn
