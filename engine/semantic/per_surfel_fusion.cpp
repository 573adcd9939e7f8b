#include "semantic/per_surfel_fusion.hpp"

#include <stdexcept>

namespace semap::semantic {

PerSurfelFusion::PerSurfelFusion(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t classes,
                                 std::uint32_t surfel_capacity, const FusionConfig& config)
    : config_(config),
      size_(size),
      intrinsics_(intrinsics),
      fusion_(ctx, surfel_capacity, classes, config.cell),
      view_(ctx, size, intrinsics),
      classes_(ctx, size.pixels(), "class map", gpu::MemoryUse::readback),
      class_prob_(ctx, size.pixels(), "class probability", gpu::MemoryUse::readback) {}

void PerSurfelFusion::follow_compaction(gpu::CommandStream& s, slam::SurfelMap& map) {
  const std::uint64_t done = map.compactions();
  if (done == compactions_seen_) return;
  // Per-surfel data can only follow the latest compaction: every frame must be seen.
  if (done != compactions_seen_ + 1)
    throw std::logic_error("per-surfel fusion: the surfel map compacted " + std::to_string(done - compactions_seen_) +
                           " times since the last frame");
  compactions_seen_ = done;
  fusion_.record_compact(s, map.remap(), map.remap_count());
}

void PerSurfelFusion::record(gpu::CommandStream& s, const FusionFrame& f) {
  follow_compaction(s, f.map);
  if (!f.fused) return;
  s.begin_stage("rendered label map");
  f.map.record_render(s, view_, f.world_to_camera, 0.0f, config_.render_footprint_px);
  s.end_stage();
  s.begin_stage("probability fusion");
  fusion_.record_update(s, f.map.surfels(), f.map.counts().surfels, view_.depth, f.prob, f.world_to_camera,
                        intrinsics_, size_);
  s.end_stage();
}

void PerSurfelFusion::record_class_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) {
  map.record_render(s, view_, world_to_camera, 0.0f, config_.render_footprint_px);
  fusion_.record_class_map(s, view_.index, map.surfels(), classes_, class_prob_, size_);
}

std::vector<std::uint8_t> PerSurfelFusion::read_class_map() {
  const auto c = classes_.download();
  return {c.begin(), c.end()};
}

// Surfels hold no segment labels in this mode.
void PerSurfelFusion::record_label_map(gpu::CommandStream&, slam::SurfelMap&, const glm::mat4&) {}

std::vector<std::uint32_t> PerSurfelFusion::read_label_map() { return no_labels(size_); }

SurfelSemantics PerSurfelFusion::surfel_semantics(slam::SurfelMap& map) {
  SurfelSemantics out = unlabelled_surfels(map);
  const std::size_t count = out.surfels.size();
  const std::uint32_t n = fusion_.classes();
  const auto P = fusion_.probabilities().download();
  const auto stamps = fusion_.stamps().download();
  for (std::size_t i = 0; i < count; ++i) {
    if (stamps[i] != out.surfels[i].label_created.y + 1) continue;  // the slot belongs to another surfel
    for (std::uint32_t c = 0; c < n; ++c)
      if (P[i * n + c] > out.confidence[i]) out.confidence[i] = P[i * n + c], out.classes[i] = static_cast<std::uint8_t>(c);
  }
  return out;
}

}  // namespace semap::semantic
