// Kernel slam/vertex_pyramid: one 2× level of a camera-space vertex map (320×240 -> 160×120 ->
// 80×60), each coarse vertex the mean of the points of its block that lie on one surface.
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/preprocess_params.hpp"
#include "gpu/texel_variants.hpp"

#include <span>
#include <vector>

namespace semap::slam {

class VertexPyramid {
public:
  // max_diff_m: block points farther in depth than this (scaled by the depth beyond 1 m) from
  // the block's median depth are left out.
  explicit VertexPyramid(gpu::Context& ctx, float max_diff_m = 0.03f, gpu::MapReads reads = gpu::MapReads::automatic);
  // Output size is in.half() (floor for odd sizes).
  void record(gpu::CommandStream& s, const gpu::Buffer& vertices_in, gpu::Buffer& vertices_out, ImageSize in) const;

  // The variant of the last dispatch: "slam/vertex_pyramid_texels" (its input through a texel buffer, where
  // it fits the device's texel limit) or "slam/vertex_pyramid" (storage buffers; gpu/texel_variants.hpp).
  std::string last_kernel() const { return kernels_.last_kernel(); }

private:
  gpu::TexelVariants<shader::PyramidParams> kernels_;
  float max_diff_;
};

std::vector<glm::vec4> vertex_pyramid_cpu(std::span<const glm::vec4> vertices, ImageSize in, float max_diff_m = 0.03f);

}  // namespace semap::slam
