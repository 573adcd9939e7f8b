// Kernel slam/intensity_gradient: intensity -> (I, dI/dx, dI/dy, valid) by Sobel, for the
// photometric term of tracking. Negative intensity (pixels without data) invalidates neighbours.
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/slam_params.hpp"

#include <span>
#include <vector>

namespace semap::slam {

class IntensityGradient {
public:
  explicit IntensityGradient(gpu::Context& ctx);
  void record(gpu::CommandStream& s, const gpu::Buffer& intensity, gpu::Buffer& gradient, ImageSize size) const;

private:
  gpu::TypedKernel<shader::IntensityParams> kernel_;
};

std::vector<glm::vec4> intensity_gradient_cpu(std::span<const float> intensity, ImageSize size);

}  // namespace semap::slam
