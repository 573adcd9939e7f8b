// Segment-wise probability fusion (paper §III-D, eqs. 5–8): every map label keeps a class
// distribution P(c) and a confidence Γ on the device (O(N · labels) memory, not O(N · surfels)).
// Per frame, kernel semantic/block_fusion accumulates each 8×8 block's contribution from the
// rendered label map L and the CNN output S̃, and semantic/label_update applies it.
#pragma once

#include "gpu/command_stream.hpp"
#include "semantic/fusion_params.hpp"
#include "base/image_size.hpp"

#include <span>
#include <vector>

namespace semap::semantic {

inline constexpr std::uint32_t kNoLabel = 0xFFFFFFFFu;

// The label table on the device: P(c) (capacity × N floats, initially 0) and Γ (capacity
// floats, initially 0), plus the per-frame fixed-point accumulators.
class LabelProbabilities {
public:
  LabelProbabilities(gpu::Context& ctx, std::uint32_t capacity, std::uint32_t classes);
  std::uint32_t capacity() const { return capacity_; }
  std::uint32_t classes() const { return classes_; }
  gpu::TypedBuffer<float>& probabilities() { return probabilities_; }
  gpu::TypedBuffer<float>& confidence() { return confidence_; }
  gpu::TypedBuffer<std::uint32_t>& weighted_sum() { return weighted_sum_; }
  gpu::TypedBuffer<std::uint32_t>& gamma_sum() { return gamma_sum_; }
  std::size_t bytes() const { return std::size_t{capacity_} * (classes_ + 1) * sizeof(float); }

private:
  std::uint32_t capacity_, classes_;
  gpu::TypedBuffer<float> probabilities_, confidence_;
  gpu::TypedBuffer<std::uint32_t> weighted_sum_, gamma_sum_;
};

class BlockFusion {
public:
  explicit BlockFusion(gpu::Context& ctx, std::uint32_t cell = 8);
  // label_map: L (size.pixels() uint, kNoLabel = φ); prob: S̃ as N × cells (NCHW floats).
  // Labels 0..label_count-1 are updated.
  void record(gpu::CommandStream& s, const gpu::Buffer& label_map, const gpu::Buffer& prob, LabelProbabilities& table,
              ImageSize size, std::uint32_t label_count) const;

private:
  std::uint32_t cell_;
  gpu::TypedKernel<shader::BlockFusionParams> block_;
  gpu::TypedKernel<shader::LabelUpdateParams> update_;
};

// CPU reference of eqs. 5–8 applied literally, block by block in raster order, with the
// renormalisation 1/Z after every update. P: capacity × N, gamma: capacity (updated in place).
void block_fusion_cpu(std::span<const std::uint32_t> label_map, std::span<const float> prob, ImageSize size,
                        std::uint32_t cell, std::uint32_t classes, std::span<float> P, std::span<float> gamma);

// Merge label b into a on the host (Γ-weighted, common/fusion.glsl merge_probability).
void merge_labels_cpu(std::span<float> P, std::span<float> gamma, std::uint32_t classes, std::uint32_t a,
                      std::uint32_t b);

}  // namespace semap::semantic
