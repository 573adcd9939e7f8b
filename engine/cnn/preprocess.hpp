// cnn/preprocess: RGB8 to the network's normalised planar input, and its CPU reference.
#pragma once

#include "cnn/cnn_params.hpp"
#include "cnn/layer_support.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace semap::cnn {

class Preprocess {
public:
  // texels: read the bytes through a uniform texel buffer of words (cnn/preprocess_texels) where
  // the device's maxTexelBufferElements allows; else, or false, through a storage buffer.
  Preprocess(gpu::Context& ctx, std::uint32_t width, std::uint32_t height, bool texels = true);
  // rgb8: width·height·3 bytes, interleaved R, G, B (buffer rounded up to whole words).
  void record(gpu::CommandStream& s, TensorView rgb8, TensorView out) const;
  bool texels() const { return texels_; }

private:
  bool texels_;
  shader::PlaneParams params_{};
  gpu::TypedKernel<shader::PlaneParams> kernel_;
};

std::vector<float> preprocess_cpu(std::span<const std::uint8_t> rgb8, std::uint32_t width, std::uint32_t height);

}  // namespace semap::cnn
