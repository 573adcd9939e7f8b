// Kernel slam/intensity_gradient: intensity -> (I, dI/dx, dI/dy, valid) by Sobel, for the
// photometric term of tracking. Negative intensity (pixels without data) invalidates neighbours.
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/slam_params.hpp"
#include "gpu/texel_variants.hpp"

#include <span>
#include <vector>

namespace semap::slam {

class IntensityGradient {
public:
  explicit IntensityGradient(gpu::Context& ctx, gpu::MapReads reads = gpu::MapReads::automatic);
  void record(gpu::CommandStream& s, const gpu::Buffer& intensity, gpu::Buffer& gradient, ImageSize size) const;

  // The variant of the last dispatch: "slam/intensity_gradient_texels" (its input through a texel buffer, where
  // it fits the device's texel limit) or "slam/intensity_gradient" (storage buffers; gpu/texel_variants.hpp).
  std::string last_kernel() const { return kernels_.last_kernel(); }

private:
  gpu::TexelVariants<shader::IntensityParams> kernels_;
};

std::vector<glm::vec4> intensity_gradient_cpu(std::span<const float> intensity, ImageSize size);

}  // namespace semap::slam
