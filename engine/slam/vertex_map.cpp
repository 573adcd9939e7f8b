#include "slam/vertex_map.hpp"

namespace semap::shader {
#include "common/camera.glsl"
}

namespace semap::slam {

VertexMap::VertexMap(gpu::Context& ctx, gpu::MapReads reads)
    : kernels_(ctx, kernels::slam_vertex_map_texels, kernels::slam_vertex_map, gpu::image_workgroup(ctx), reads) {}

void VertexMap::record(gpu::CommandStream& s, const gpu::Buffer& depth_m, gpu::Buffer& vertices, ImageSize size,
                       glm::vec4 intrinsics) const {
  depth_m.check_range(0, size.pixels() * 4, "slam/vertex_map depth");
  vertices.check_range(0, size.pixels() * 16, "slam/vertex_map output");
  const shader::ImageParams p{.intrinsics = intrinsics,
                              .width = size.width,
                              .height = size.height,
                              .pad0 = 0u,
                              .pad1 = 0u};
  kernels_.dispatch_map(s, depth_m, gpu::MapElement::f32, size.pixels(), gpu::writes(vertices), p, size.width,
                        size.height);
}

std::vector<glm::vec4> vertex_map_cpu(std::span<const float> depth_m, ImageSize size, glm::vec4 intrinsics) {
  std::vector<glm::vec4> out(size.pixels());
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const std::size_t i = std::size_t{y} * size.width + x;
      const float d = depth_m[i];
      out[i] = d > 0.0f ? glm::vec4(shader::back_project(intrinsics, float(x), float(y), d), 1.0f) : glm::vec4(0.0f);
    }
  return out;
}

}  // namespace semap::slam
