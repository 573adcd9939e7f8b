#include "semantic/block_fusion.hpp"

#include <map>

namespace semap::shader {
#include "common/fusion.glsl"
}

namespace semap::semantic {

LabelProbabilities::LabelProbabilities(gpu::Context& ctx, std::uint32_t capacity, std::uint32_t classes)
    : capacity_(capacity),
      classes_(classes),
      probabilities_(ctx, std::size_t{capacity} * classes, "label probabilities"),
      confidence_(ctx, capacity, "label confidence"),
      weighted_sum_(ctx, std::size_t{capacity} * classes, "label weighted sums"),
      gamma_sum_(ctx, capacity, "label gamma sums") {
  if (capacity == 0 || classes == 0) throw std::invalid_argument("label table: capacity and classes must be positive");
  // P and Γ start at 0 (paper §III-D); the accumulators start (and are left by label_update) empty.
  probabilities_.raw().fill_bytes(0);
  confidence_.raw().fill_bytes(0);
  weighted_sum_.raw().fill_bytes(0);
  gamma_sum_.raw().fill_bytes(0);
}

BlockFusion::BlockFusion(gpu::Context& ctx, std::uint32_t cell)
    : cell_(cell),
      block_(ctx, kernels::semantic_block_fusion, gpu::linear_workgroup(ctx), gpu::SpecConstants().set(kernels::semantic_block_fusion.CELL, cell)),
      update_(ctx, kernels::semantic_label_update, gpu::linear_workgroup(ctx)) {}

void BlockFusion::record(gpu::CommandStream& s, const gpu::Buffer& label_map, const gpu::Buffer& prob,
                           LabelProbabilities& t, ImageSize size, std::uint32_t label_count) const {
  if (size.width % cell_ || size.height % cell_)
    throw std::invalid_argument("semantic/block_fusion: image " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " is not a whole number of " + std::to_string(cell_) +
                                "-pixel blocks");
  if (label_count > t.capacity()) throw std::out_of_range("semantic/label_update: label count over the table capacity");
  const ImageSize cells{size.width / cell_, size.height / cell_};
  label_map.check_range(0, size.pixels() * 4, "semantic/block_fusion label map");
  prob.check_range(0, cells.pixels() * t.classes() * 4, "semantic/block_fusion probabilities");
  const shader::BlockFusionParams bp{.width = size.width,
                                     .height = size.height,
                                     .cells_x = cells.width,
                                     .cells_y = cells.height,
                                     .classes = t.classes(),
                                     .label_capacity = t.capacity(),
                                     .pad0 = 0u,
                                     .pad1 = 0u};
  // Per cell: its cell² labels and N probabilities; about two labels per cell add N + 1
  // accumulators each (atomic read-modify-write). The label tables are bound at capacity, so
  // their declared ranges say nothing of what a frame touches.
  const double n = t.classes(), cell_count = double(cells.pixels());
  s.annotate({.read_bytes = cell_count * (double(cell_) * cell_ * 4 + n * 4 + 2 * (n + 1) * 4),
              .written_bytes = cell_count * 2 * (n + 1) * 4,
              .flops = cell_count * (double(cell_) * cell_ + 2 * 3 * n),
              .flops_known = true});
  s.dispatch(block_, {gpu::reads(label_map), gpu::reads(prob), gpu::reads_writes(t.weighted_sum()), gpu::reads_writes(t.gamma_sum())},
             bp, block_.groups_for(static_cast<std::uint32_t>(cells.pixels())));
  if (label_count == 0) return;
  const shader::LabelUpdateParams up{.label_count = label_count,
                                     .classes = t.classes(),
                                     .pad0 = 0u,
                                     .pad1 = 0u};
  // Per label in use: its accumulators and (P, Γ) read, (P, Γ) written and the accumulators cleared.
  s.annotate({.read_bytes = double(label_count) * (2 * n + 2) * 4,
              .written_bytes = double(label_count) * (2 * n + 2) * 4,
              .flops = double(label_count) * 6 * n,
              .flops_known = true});
  s.dispatch(update_, {gpu::reads_writes(t.weighted_sum()), gpu::reads_writes(t.gamma_sum()),
                       gpu::reads_writes(t.probabilities()), gpu::reads_writes(t.confidence())},
             up, update_.groups_for(label_count));
}

void block_fusion_cpu(std::span<const std::uint32_t> L, std::span<const float> prob, ImageSize size,
                        std::uint32_t cell, std::uint32_t classes, std::span<float> P, std::span<float> gamma) {
  const ImageSize cells{size.width / cell, size.height / cell};
  const std::size_t capacity = gamma.size();
  for (std::uint32_t t = 0; t < cells.height; ++t)
    for (std::uint32_t s = 0; s < cells.width; ++s) {
      // C_v and C_v,l (eqs. 5–6) and U_v (eq. 7) for block v = (s, t).
      std::map<std::uint32_t, std::uint32_t> count;
      std::uint32_t labelled = 0;
      for (std::uint32_t y = cell * t; y < cell * (t + 1); ++y)
        for (std::uint32_t x = cell * s; x < cell * (s + 1); ++x) {
          const std::uint32_t l = L[std::size_t{y} * size.width + x];
          if (l == kNoLabel || l >= capacity) continue;
          ++labelled;
          ++count[l];
        }
      const std::size_t v = std::size_t{t} * cells.width + s;
      for (const auto& [l, n] : count) {
        const float g = shader::block_weight(n, labelled);
        float z = 0;
        for (std::uint32_t c = 0; c < classes; ++c) {
          float& p = P[l * classes + c];
          p = shader::fuse_probability(gamma[l], p, g * prob[c * cells.pixels() + v], g);
          z += p;
        }
        for (std::uint32_t c = 0; c < classes; ++c) P[l * classes + c] /= z;  // eq. 8's 1/Z
        gamma[l] += g;
      }
    }
}

void merge_labels_cpu(std::span<float> P, std::span<float> gamma, std::uint32_t classes, std::uint32_t a,
                      std::uint32_t b) {
  for (std::uint32_t c = 0; c < classes; ++c)
    P[a * classes + c] = shader::merge_probability(gamma[a], P[a * classes + c], gamma[b], P[b * classes + c]);
  gamma[a] += gamma[b];
  gamma[b] = 0;
  for (std::uint32_t c = 0; c < classes; ++c) P[b * classes + c] = 0;
}

}  // namespace semap::semantic
