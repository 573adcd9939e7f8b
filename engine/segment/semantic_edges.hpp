// Kernels segment/class_median and segment/semantic_edges: the CNN's class map S̃^c (W/8 × H/8)
// filtered by a 3×3 median, upsampled ×8 by nearest neighbour, and turned into semantic edges
// B^s (paper eq. 4), OR-ed with the geometric edges: B = B^g ∨ B^s.
//
// semap can add one condition to eq. 4: at least one of the two cells must be one the network is
// sure of (its probability of the filtered class at least min_confidence). Measured on the 200
// handheld validation frames of tools/train (20 rooms no training frame shows), the shipped
// network's class changes between neighbouring cells are real class boundaries 23–31 % of the
// time where both sides are below 0.6, and 82 % where one side is above 0.95: such edges cut
// large surfaces (a bed the network partly calls floor) into segments that keep the network's
// mistake. But the shipped network is also unsure where it is right about paintings, so a gate
// that helps beds removes the painting edges the semantic edges exist for; it is off by default.
#pragma once

#include "gpu/command_stream.hpp"
#include "gpu/texel_variants.hpp"
#include "segment/segment_params.hpp"
#include "base/image_size.hpp"

#include <span>
#include <vector>

namespace semap::segment {

// Set on the filtered class of a cell the network is unsure of.
inline constexpr std::uint32_t kUnsureBit = 0x80000000u;

struct SemanticEdgeConfig {
  bool use_semantic = true;     // false: B = B^g (the paper's geometric-only mode)
  // 0 (the default): every cell draws edges, paper eq. 4 as written. 0.6 measured on validation
  // room 30001 (100 frames): bed 77 -> 97 %, painting 95 -> 1 %, pixel average +4.3, class
  // average -8.0 points: that network is right but unsure on paintings, so the gate turns the
  // method into its geometric-only mode there (benchmarks/RESULTS.md, issue 12 section).
  float min_confidence = 0.0f;
};

class SemanticEdges {
public:
  // texel_reads: segment/semantic_edges reads its maps through texel views (its _texels variant)
  // wherever a frame's map fits one on this device; false: always through storage buffers.
  explicit SemanticEdges(gpu::Context& ctx, bool texel_reads = true);
  // classes: S̃^c (cells.pixels() uint); prob: S̃ (N × cells floats, channel-major); filtered:
  // scratch of cells.pixels() uint (the median, with kUnsureBit where unsure).
  void record(gpu::CommandStream& s, const gpu::Buffer& geometric, const gpu::Buffer& classes, const gpu::Buffer& prob,
              gpu::Buffer& filtered, gpu::Buffer& edges, ImageSize size, ImageSize cells, std::uint32_t classes_n,
              const SemanticEdgeConfig& config = {}) const;

  // The variant record uses for a frame of this size.
  bool reads_texels(ImageSize size) const;

private:
  gpu::TypedKernel<shader::SemanticEdgeParams> median_;
  gpu::TexelVariants<shader::SemanticEdgeParams> edges_;
};

std::vector<std::uint32_t> class_median_cpu(std::span<const std::uint32_t> classes, ImageSize cells);
// The median, with kUnsureBit where prob (N × cells) of the filtered class is below min_confidence.
std::vector<std::uint32_t> class_median_cpu(std::span<const std::uint32_t> classes, std::span<const float> prob,
                                            ImageSize cells, std::uint32_t classes_n, float min_confidence);
// B from B^g and the (already filtered) class map.
std::vector<std::uint32_t> semantic_edges_cpu(std::span<const std::uint32_t> geometric,
                                              std::span<const std::uint32_t> filtered, ImageSize size, ImageSize cells,
                                              bool use_semantic = true);

}  // namespace semap::segment
