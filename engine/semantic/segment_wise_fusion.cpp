#include "semantic/segment_wise_fusion.hpp"

#include <chrono>

namespace semap::shader {
#include "common/label.glsl"
}

namespace semap::semantic {

SegmentWiseFusion::SegmentWiseFusion(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t classes,
                                     const FusionConfig& config)
    : config_(config),
      size_(size),
      intrinsics_(intrinsics),
      label_write_(ctx, config.max_label_confidence),
      block_fusion_(ctx, config.cell),
      render_(ctx),
      labels_(ctx, config.label_capacity, classes),
      view_(ctx, size, intrinsics, config.render_footprint_px),
      rendered_(ctx, size.pixels(), "rendered labels", gpu::MemoryUse::readback),
      frame_labels_(ctx, size.pixels(), "frame labels"),
      holders_(ctx, config.label_capacity, "label holders", gpu::MemoryUse::readback),
      classes_(ctx, size.pixels(), "class map", gpu::MemoryUse::readback),
      class_prob_(ctx, size.pixels(), "class probability", gpu::MemoryUse::readback) {
  if (config.mode != FusionMode::segment && config.mode != FusionMode::geometric)
    throw std::invalid_argument(std::string("segment-wise fusion cannot run mode ") + mode_name(config.mode));
}

void SegmentWiseFusion::record_render(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera,
                                      const slam::RenderedView* offered) {
  drawn_ = &view_.record(s, map, world_to_camera, offered);
  render_.record_label_map(s, drawn_->index, map.surfels(), labels_.resolve(), rendered_, size_, labels_.capacity());
}

void SegmentWiseFusion::record(gpu::CommandStream& s, const FusionFrame& f) {
  ++frame_;
  if (!f.segmenter) throw std::logic_error("segment-wise fusion: the frame has no segments");
  if (!f.fused) return;
  // The map's labels at T_t, for propagation.
  s.begin_stage("rendered label map");
  record_render(s, f.map, f.world_to_camera, f.view);
  s.end_stage();
}

bool SegmentWiseFusion::host_step(const FusionFrame& f, std::vector<gpu::StageTime>& host_times) {
  if (!f.fused) return false;
  // Propagation and merging on the host (Tateno et al. 2015).
  const auto t0 = std::chrono::steady_clock::now();
  const auto segments = f.segmenter->segments().download();
  const auto area = f.segmenter->areas().download();
  const auto rendered = rendered_.download();
  // P and Γ are read only when a merge is proposed (a few frames in ten).
  std::vector<float> P, gamma;
  const segment::MergeVeto veto = [&](std::uint32_t a, std::uint32_t b) {
    if (!(config_.merge_veto_gamma > 0.0f)) return false;
    if (gamma.empty()) {
      P = labels_.probabilities().probabilities().download();
      gamma = labels_.probabilities().confidence().download();
    }
    return semantic::settled_classes_differ(P, gamma, labels_.classes(), a, b, config_.merge_veto_gamma);
  };
  const auto result =
      segment::propagate_labels(segments, area, rendered, size_, labels_.table(), config_.propagation, veto);
  counts_.merges_vetoed += result.vetoed;
  counts_.frame_segments = result.propagated + result.created + result.refused;
  counts_.merges += result.merges.size();
  counts_.labels_refused = labels_.table().refused();
  labels_.merged(result.merges);
  frame_labels_.upload(result.pixel_labels);
  host_times.push_back({"label propagation (host)",
                        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});
  return true;
}

void SegmentWiseFusion::record_second(gpu::CommandStream& s, const FusionFrame& f) {
  // Surfels take their segment's label; L after the update; probability fusion (eqs. 5–8).
  s.begin_stage("map update");
  label_write_.record_write(s, f.map.surfels(), f.map.counts().surfels, drawn_->depth, frame_labels_, f.world_to_camera,
                            intrinsics_, size_, labels_.capacity());
  s.end_stage();
  s.begin_stage("rendered label map");
  render_.record_label_map(s, drawn_->index, f.map.surfels(), labels_.resolve(), rendered_, size_, labels_.capacity());
  s.end_stage();
  s.begin_stage("probability fusion");
  block_fusion_.record(s, rendered_, f.prob, labels_.probabilities(), size_, labels_.table().high_water());
  s.end_stage();
  recycle_now_ = config_.recycle_interval > 0 && frame_ % config_.recycle_interval == 0;
  if (recycle_now_)
    label_write_.record_histogram(s, f.map.surfels(), f.map.counts().surfels, labels_.resolve(), holders_,
                                  labels_.capacity());
}

void SegmentWiseFusion::finish(const FusionFrame& f) {
  if (f.fused && recycle_now_) counts_.recycled += labels_.recycle(holders_.download());
  recycle_now_ = false;
  counts_.labels = labels_.table().live();
}

void SegmentWiseFusion::record_class_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) {
  record_render(s, map, world_to_camera);
  render_.record_class_map(s, rendered_, labels_.probabilities(), classes_, class_prob_, size_);
}

std::vector<std::uint8_t> SegmentWiseFusion::read_class_map() {
  const auto c = classes_.download();
  return {c.begin(), c.end()};
}

void SegmentWiseFusion::record_label_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) {
  record_render(s, map, world_to_camera);
}

std::vector<std::uint32_t> SegmentWiseFusion::read_label_map() { return rendered_.download(); }

SurfelSemantics SegmentWiseFusion::surfel_semantics(slam::SurfelMap& map) {
  SurfelSemantics out = unlabelled_surfels(map);
  const std::size_t count = out.surfels.size();
  const std::uint32_t n = labels_.classes();
  const auto P = labels_.probabilities().probabilities().download();
  const auto gamma = labels_.probabilities().confidence().download();
  auto& table = labels_.table();
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t held = shader::surfel_label_decode(out.surfels[i].label_created.x);
    if (held == segment::LabelTable::kNone || !table.in_use(held)) continue;
    const std::uint32_t l = out.labels[i] = table.find(held);
    if (!(gamma[l] > 0.0f)) continue;
    for (std::uint32_t c = 0; c < n; ++c)
      if (P[std::size_t{l} * n + c] > out.confidence[i])
        out.confidence[i] = P[std::size_t{l} * n + c], out.classes[i] = static_cast<std::uint8_t>(c);
  }
  return out;
}

}  // namespace semap::semantic
