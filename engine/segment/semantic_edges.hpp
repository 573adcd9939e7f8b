// Kernels segment/class_median and segment/semantic_edges: the CNN's class map S̃^c (W/8 × H/8)
// filtered by a 3×3 median, upsampled ×8 by nearest neighbour, and turned into semantic edges
// B^s (paper eq. 4), OR-ed with the geometric edges: B = B^g ∨ B^s.
#pragma once

#include "gpu/command_stream.hpp"
#include "segment/segment_params.hpp"
#include "base/image_size.hpp"

#include <span>
#include <vector>

namespace semap::segment {

class SemanticEdges {
public:
  explicit SemanticEdges(gpu::Context& ctx);
  // classes: S̃^c (cells.pixels() uint); filtered: scratch of the same size (the median);
  // use_semantic = false gives B = B^g (the paper's geometric-only mode).
  void record(gpu::CommandStream& s, const gpu::Buffer& geometric, const gpu::Buffer& classes, gpu::Buffer& filtered,
              gpu::Buffer& edges, ImageSize size, ImageSize cells, bool use_semantic = true) const;

private:
  gpu::TypedKernel<shader::SemanticEdgeParams> median_;
  gpu::TypedKernel<shader::SemanticEdgeParams> edges_;
};

std::vector<std::uint32_t> class_median_cpu(std::span<const std::uint32_t> classes, ImageSize cells);
// B from B^g and the (already filtered) class map.
std::vector<std::uint32_t> semantic_edges_cpu(std::span<const std::uint32_t> geometric,
                                              std::span<const std::uint32_t> filtered, ImageSize size, ImageSize cells,
                                              bool use_semantic = true);

}  // namespace semap::segment
