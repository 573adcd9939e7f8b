#include "segment/geometric_edges.hpp"

namespace semap::shader {
#include "common/edges.glsl"
}

namespace semap::segment {

GeometricEdges::GeometricEdges(gpu::Context& ctx, bool texel_reads)
    : kernels_(ctx, kernels::segment_geometric_edges_texels, kernels::segment_geometric_edges, gpu::image_workgroup(ctx),
               texel_reads ? gpu::MapReads::automatic : gpu::MapReads::storage) {}

bool GeometricEdges::reads_texels(ImageSize size) const { return kernels_.reads_texels(size.pixels()); }

void GeometricEdges::record(gpu::CommandStream& s, const gpu::Buffer& vertices, const gpu::Buffer& normals,
                            gpu::Buffer& edges, ImageSize size, const GeometricEdgeConfig& c) const {
  vertices.check_range(0, size.pixels() * 16, "segment/geometric_edges vertices");
  normals.check_range(0, size.pixels() * 16, "segment/geometric_edges normals");
  edges.check_range(0, size.pixels() * 4, "segment/geometric_edges output");
  const shader::GeometricEdgeParams p{.width = size.width,
                                      .height = size.height,
                                      .tau_concavity = c.tau_concavity,
                                      .tau_dist_base = c.tau_dist_base,
                                      .tau_dist_quad = c.tau_dist_quad,
                                      .pad0 = 0u,
                                      .pad1 = 0u,
                                      .pad2 = 0u};
  // Per pixel, each byte once: vertex and normal, the edge word; ~25 flops per neighbour.
  const double px = double(size.pixels());
  s.annotate({.read_bytes = px * 32, .written_bytes = px * 4, .flops = px * 200, .flops_known = true});
  constexpr std::uint32_t kPixelsPerInvocation = 4;  // PX of segment/geometric_edges
  const auto& kernel = kernels_.kernel(reads_texels(size));
  constexpr VkFormat kRows = VK_FORMAT_R32G32B32A32_SFLOAT;
  s.dispatch(kernel,
             {gpu::reads_rows(vertices, kRows, 0, size.pixels() * 16), gpu::reads_rows(normals, kRows, 0, size.pixels() * 16),
              gpu::writes(edges)},
             p, kernel.groups_for((size.width + kPixelsPerInvocation - 1) / kPixelsPerInvocation, size.height));
}

std::vector<std::uint32_t> geometric_edges_cpu(std::span<const glm::vec4> v, std::span<const glm::vec4> n,
                                               ImageSize size, const GeometricEdgeConfig& c) {
  std::vector<std::uint32_t> out(size.pixels());
  const int w = static_cast<int>(size.width), h = static_cast<int>(size.height);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + x;
      glm::vec2 terms(0.0f);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const std::size_t j = std::size_t(qy) * w + qx;
          terms = glm::max(terms, shader::edge_terms(v[i], n[i], v[j], n[j]));
        }
      out[i] = shader::geometric_edge(v[i], n[i], terms, c.tau_concavity, c.tau_dist_base, c.tau_dist_quad);
    }
  return out;
}

}  // namespace semap::segment
