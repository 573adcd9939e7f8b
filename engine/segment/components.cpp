#include "segment/components.hpp"

#include <numeric>

namespace semap::segment {

Components::Components(gpu::Context& ctx)
    // components_local keeps its tile as a 64-bit mask: 8×8 on every device (64 invocations, a
    // whole number of subgroups of 4 to 64).
    : local_(ctx, kernels::segment_components_local, gpu::Workgroup{8, 8, 1}),
      merge_(ctx, kernels::segment_components_merge, gpu::linear_workgroup(ctx)),
      compress_(ctx, kernels::segment_components_compress, gpu::image_workgroup(ctx)) {}

void Components::record(gpu::CommandStream& s, const gpu::Buffer& edges, gpu::Buffer& labels, gpu::Buffer& area,
                        ImageSize size) const {
  edges.check_range(0, size.pixels() * 4, "segment/components edges");
  labels.check_range(0, size.pixels() * 4, "segment/components labels");
  area.check_range(0, size.pixels() * 4, "segment/components area");
  // components_merge joins exactly the tiles (workgroups) of components_local.
  const auto& tile = local_.workgroup();
  const shader::ComponentParams p{.width = size.width,
                                  .height = size.height,
                                  .tile_width = tile.x,
                                  .tile_height = tile.y};
  const auto groups = local_.groups_for(size.width, size.height);
  const std::uint32_t border_pairs =
      (size.height - 1) / tile.y * size.width + (size.width - 1) / tile.x * size.height;
  s.dispatch(local_, {gpu::reads(edges), gpu::writes(labels)}, p, groups);
  s.dispatch(merge_, {gpu::reads(edges), gpu::reads_writes(labels)}, p, merge_.groups_for(border_pairs));
  s.fill(area, 0, 0, size.pixels() * 4);
  s.dispatch(compress_, {gpu::reads_writes(labels), gpu::reads_writes(area)}, p, groups);
}

std::vector<std::uint32_t> components_cpu(std::span<const std::uint32_t> edges, ImageSize size) {
  std::vector<std::uint32_t> parent(size.pixels());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  auto unite = [&](std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b) parent[b] = a;
    else if (b < a) parent[a] = b;
  };
  const std::uint32_t w = size.width;
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < w; ++x) {
      const std::uint32_t i = y * w + x;
      if (edges[i]) continue;
      if (x > 0 && !edges[i - 1]) unite(i, i - 1);
      if (y > 0 && !edges[i - w]) unite(i, i - w);
    }
  std::vector<std::uint32_t> labels(size.pixels());
  for (std::uint32_t i = 0; i < labels.size(); ++i) labels[i] = edges[i] ? kNoLabel : find(i);
  return labels;
}

}  // namespace semap::segment
