#include "slam/vertex_pyramid.hpp"

namespace semap::shader {
#include "common/pyramid.glsl"
}

namespace semap::slam {

VertexPyramid::VertexPyramid(gpu::Context& ctx, float max_diff_m, gpu::MapReads reads)
    : kernels_(ctx, kernels::slam_vertex_pyramid_texels, kernels::slam_vertex_pyramid, gpu::image_workgroup(ctx), reads), max_diff_(max_diff_m) {}

void VertexPyramid::record(gpu::CommandStream& s, const gpu::Buffer& vertices_in, gpu::Buffer& vertices_out,
                           ImageSize in) const {
  const ImageSize out = in.half();
  if (out.pixels() == 0) throw std::invalid_argument("slam/vertex_pyramid: input smaller than 2×2");
  vertices_in.check_range(0, in.pixels() * 16, "slam/vertex_pyramid input");
  vertices_out.check_range(0, out.pixels() * 16, "slam/vertex_pyramid output");
  const shader::PyramidParams p{.in_width = in.width,
                                .in_height = in.height,
                                .out_width = out.width,
                                .out_height = out.height,
                                .max_diff = max_diff_,
                                .pad0 = 0u,
                                .pad1 = 0u,
                                .pad2 = 0u};
  kernels_.dispatch_map(s, vertices_in, gpu::MapElement::vec4, in.pixels(), gpu::writes(vertices_out), p, out.width,
                        out.height);
}

std::vector<glm::vec4> vertex_pyramid_cpu(std::span<const glm::vec4> v, ImageSize in, float max_diff_m) {
  const ImageSize out = in.half();
  std::vector<glm::vec4> result(out.pixels());
  for (std::uint32_t y = 0; y < out.height; ++y)
    for (std::uint32_t x = 0; x < out.width; ++x) {
      const std::size_t i = std::size_t{2 * y} * in.width + 2 * x;
      result[std::size_t{y} * out.width + x] =
          shader::pyramid_vertex(v[i], v[i + 1], v[i + in.width], v[i + in.width + 1], max_diff_m);
    }
  return result;
}

}  // namespace semap::slam
