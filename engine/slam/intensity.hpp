// Kernel slam/intensity: RGBA8 colour -> intensity in [0, 1] at any pyramid level (block mean).
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/slam_params.hpp"
#include "gpu/texel_variants.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace semap::slam {

class Intensity {
public:
  explicit Intensity(gpu::Context& ctx, gpu::MapReads reads = gpu::MapReads::automatic);
  // color: one RGBA8 word per pixel of `in` (r in the low byte); output in.width/stride × in.height/stride.
  void record(gpu::CommandStream& s, const gpu::Buffer& color, gpu::Buffer& intensity, ImageSize in,
              std::uint32_t stride) const;

  // The variant of the last dispatch: "slam/intensity_texels" (its input through a texel buffer, where
  // it fits the device's texel limit) or "slam/intensity" (storage buffers; gpu/texel_variants.hpp).
  std::string last_kernel() const { return kernels_.last_kernel(); }

private:
  gpu::TexelVariants<shader::IntensityParams> kernels_;
};

std::vector<float> intensity_cpu(std::span<const std::uint32_t> color, ImageSize in, std::uint32_t stride);

}  // namespace semap::slam
