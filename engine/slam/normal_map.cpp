#include "slam/normal_map.hpp"

namespace semap::shader {
#include "common/normal.glsl"
}

namespace semap::slam {

NormalMap::NormalMap(gpu::Context& ctx, gpu::MapReads reads)
    : kernels_(ctx, kernels::slam_normal_map_texels, kernels::slam_normal_map, gpu::image_workgroup(ctx), reads) {}

void NormalMap::record(gpu::CommandStream& s, const gpu::Buffer& vertices, gpu::Buffer& normals,
                       ImageSize size) const {
  vertices.check_range(0, size.pixels() * 16, "slam/normal_map vertices");
  normals.check_range(0, size.pixels() * 16, "slam/normal_map output");
  const shader::ImageParams p{.intrinsics = glm::vec4(0.0f),
                              .width = size.width,
                              .height = size.height,
                              .pad0 = 0u,
                              .pad1 = 0u};
  kernels_.dispatch_map(s, vertices, gpu::MapElement::vec4, size.pixels(), gpu::writes(normals), p, size.width,
                        size.height);
}

std::vector<glm::vec4> normal_map_cpu(std::span<const glm::vec4> v, ImageSize size) {
  std::vector<glm::vec4> out(size.pixels(), glm::vec4(0.0f));
  const std::size_t w = size.width;
  for (std::uint32_t y = 1; y + 1 < size.height; ++y)
    for (std::uint32_t x = 1; x + 1 < size.width; ++x) {
      const std::size_t i = y * w + x;
      out[i] = shader::normal_from_neighbours(v[i - 1], v[i + 1], v[i - w], v[i + w]);
    }
  return out;
}

}  // namespace semap::slam
