#include "segment/semantic_edges.hpp"

#include <algorithm>

namespace semap::shader {
#include "common/edges.glsl"
}

namespace semap::segment {
namespace {

shader::SemanticEdgeParams params(ImageSize size, ImageSize cells, bool use_semantic, float min_confidence = 0.0f,
                                  std::uint32_t classes = 0) {
  if (cells.width == 0 || cells.height == 0 || size.width % cells.width || size.height % cells.height ||
      size.width / cells.width != size.height / cells.height)
    throw std::invalid_argument("segment/semantic_edges: class map " + std::to_string(cells.width) + "x" +
                                std::to_string(cells.height) + " is not a whole downscale of " +
                                std::to_string(size.width) + "x" + std::to_string(size.height));
  return {.width = size.width,
          .height = size.height,
          .cells_x = cells.width,
          .cells_y = cells.height,
          .cell = size.width / cells.width,
          .use_semantic = use_semantic ? 1u : 0u,
          .min_confidence = min_confidence,
          .classes = classes};
}

}  // namespace

SemanticEdges::SemanticEdges(gpu::Context& ctx, bool texel_reads)
    : median_(ctx, kernels::segment_class_median, gpu::image_workgroup(ctx)),
      edges_(ctx, kernels::segment_semantic_edges_texels, kernels::segment_semantic_edges, gpu::image_workgroup(ctx),
             texel_reads ? gpu::MapReads::automatic : gpu::MapReads::storage) {}

// The geometric edges are the larger map (the class map has 1/64 of its pixels).
bool SemanticEdges::reads_texels(ImageSize size) const { return edges_.reads_texels(size.pixels()); }

void SemanticEdges::record(gpu::CommandStream& s, const gpu::Buffer& geometric, const gpu::Buffer& classes,
                           const gpu::Buffer& prob, gpu::Buffer& filtered, gpu::Buffer& edges, ImageSize size,
                           ImageSize cells, std::uint32_t classes_n, const SemanticEdgeConfig& config) const {
  if (!(config.min_confidence >= 0.0f && config.min_confidence <= 1.0f))
    throw std::invalid_argument("segment/semantic_edges: min_confidence " + std::to_string(config.min_confidence) +
                                " outside [0, 1]");
  const auto p = params(size, cells, config.use_semantic, config.min_confidence, classes_n);
  geometric.check_range(0, size.pixels() * 4, "segment/semantic_edges geometric edges");
  classes.check_range(0, cells.pixels() * 4, "segment/class_median classes");
  prob.check_range(0, std::size_t{cells.pixels()} * classes_n * 4, "segment/class_median probabilities");
  filtered.check_range(0, cells.pixels() * 4, "segment/class_median output");
  edges.check_range(0, size.pixels() * 4, "segment/semantic_edges output");
  s.dispatch(median_, {gpu::reads(classes), gpu::writes(filtered), gpu::reads(prob)}, p,
             median_.groups_for(cells.width, cells.height));
  const auto& k = edges_.kernel(reads_texels(size));
  constexpr VkFormat kWords = VK_FORMAT_R32_UINT;
  s.dispatch(k,
             {gpu::reads_rows(geometric, kWords, 0, size.pixels() * 4), gpu::reads_rows(filtered, kWords, 0, cells.pixels() * 4),
              gpu::writes(edges)},
             p, k.groups_for(size.width, size.height));
}

std::vector<std::uint32_t> class_median_cpu(std::span<const std::uint32_t> c, ImageSize cells) {
  std::vector<std::uint32_t> out(cells.pixels());
  const int w = static_cast<int>(cells.width), h = static_cast<int>(cells.height);
  auto at = [&](int x, int y) { return c[std::size_t(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)]; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out[std::size_t(y) * w + x] = shader::median9(at(x - 1, y - 1), at(x, y - 1), at(x + 1, y - 1), at(x - 1, y),
                                                    at(x, y), at(x + 1, y), at(x - 1, y + 1), at(x, y + 1),
                                                    at(x + 1, y + 1));
  return out;
}

std::vector<std::uint32_t> class_median_cpu(std::span<const std::uint32_t> classes, std::span<const float> prob,
                                            ImageSize cells, std::uint32_t classes_n, float min_confidence) {
  auto out = class_median_cpu(classes, cells);
  if (min_confidence <= 0.0f) return out;
  if (prob.size() < std::size_t{cells.pixels()} * classes_n)
    throw std::invalid_argument("class_median_cpu: " + std::to_string(prob.size()) + " probabilities for " +
                                std::to_string(classes_n) + " x " + std::to_string(cells.pixels()) + " cells");
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!(out[i] < classes_n && prob[out[i] * std::size_t{cells.pixels()} + i] >= min_confidence))
      out[i] |= kUnsureBit;
  return out;
}

std::vector<std::uint32_t> semantic_edges_cpu(std::span<const std::uint32_t> geometric,
                                              std::span<const std::uint32_t> filtered, ImageSize size, ImageSize cells,
                                              bool use_semantic) {
  const auto p = params(size, cells, use_semantic);
  std::vector<std::uint32_t> out(geometric.begin(), geometric.end());
  if (!use_semantic) return out;
  auto cls = [&](std::uint32_t x, std::uint32_t y) { return filtered[(y / p.cell) * cells.width + x / p.cell]; };
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const std::uint32_t x1 = std::min(x + 1, size.width - 1), y1 = std::min(y + 1, size.height - 1);
      out[std::size_t{y} * size.width + x] |=
          shader::semantic_edge(cls(x, y), cls(x1, y), cls(x, y1), cls(x1, y1), x + 1 < size.width, y + 1 < size.height);
    }
  return out;
}

}  // namespace semap::segment
