#include "slam/normal_map.hpp"

#include <algorithm>

namespace semap::shader {
#include "common/normal.glsl"
}

namespace semap::slam {

NormalMap::NormalMap(gpu::Context& ctx, gpu::MapReads reads)
    : kernels_(ctx, kernels::slam_normal_map_texels, kernels::slam_normal_map, gpu::image_workgroup(ctx), reads) {}

void NormalMap::record(gpu::CommandStream& s, const gpu::Buffer& vertices, gpu::Buffer& normals,
                       ImageSize size, std::uint32_t radius) const {
  vertices.check_range(0, size.pixels() * 16, "slam/normal_map vertices");
  normals.check_range(0, size.pixels() * 16, "slam/normal_map output");
  const shader::ImageParams p{.intrinsics = glm::vec4(0.0f),
                              .width = size.width,
                              .height = size.height,
                              .radius = radius,
                              .pad1 = 0u};
  kernels_.dispatch_map(s, vertices, gpu::MapElement::vec4, size.pixels(), gpu::writes(normals), p, size.width,
                        size.height);
}

std::vector<glm::vec4> normal_map_cpu(std::span<const glm::vec4> v, ImageSize size, std::uint32_t radius) {
  std::vector<glm::vec4> out(size.pixels(), glm::vec4(0.0f));
  const std::size_t w = size.width;
  const std::uint32_t r = std::max(1u, radius);
  for (std::uint32_t y = r; y + r < size.height; ++y)
    for (std::uint32_t x = r; x + r < size.width; ++x) {
      const std::size_t i = y * w + x;
      out[i] = shader::normal_from_neighbours(v[i - r], v[i + r], v[i - r * w], v[i + r * w]);
    }
  return out;
}

}  // namespace semap::slam
