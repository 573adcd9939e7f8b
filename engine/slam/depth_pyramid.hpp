// Kernel slam/depth_pyramid: one 2× level of metric depth (320×240 -> 160×120 -> 80×60).
#pragma once

#include "gpu/command_stream.hpp"
#include "slam/image_size.hpp"
#include "slam/preprocess_params.hpp"

#include <span>
#include <vector>

namespace semap::slam {

class DepthPyramid {
public:
  // max_diff: block pixels farther than this from the block's reference depth are left out.
  explicit DepthPyramid(gpu::Context& ctx, float max_diff_m = 0.03f);
  // Output size is in.half() (floor for odd sizes).
  void record(gpu::CommandStream& s, const gpu::Buffer& depth_in, gpu::Buffer& depth_out, ImageSize in) const;

private:
  gpu::TypedKernel<shader::PyramidParams> kernel_;
  float max_diff_;
};

std::vector<float> depth_pyramid_cpu(std::span<const float> depth, ImageSize in, float max_diff_m = 0.03f);

}  // namespace semap::slam
