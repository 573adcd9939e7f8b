#include "pipeline/semantic_mapping.hpp"

#include <chrono>
#include <stdexcept>

namespace semap::shader {
#include "common/label.glsl"
}

namespace semap::pipeline {
namespace {

constexpr std::uint32_t kNone = segment::LabelTable::kNone;

std::vector<std::uint8_t> upsample_classes(std::span<const std::uint32_t> cells, ImageSize cell_size, ImageSize size) {
  std::vector<std::uint8_t> out(size.pixels());
  const std::uint32_t f = size.width / cell_size.width;
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x)
      out[std::size_t{y} * size.width + x] =
          static_cast<std::uint8_t>(cells[std::min(y / f, cell_size.height - 1) * cell_size.width + std::min(x / f, cell_size.width - 1)]);
  return out;
}

}  // namespace

SemanticMode parse_mode(std::string_view name) {
  if (name == "segment") return SemanticMode::segment;
  if (name == "geometric") return SemanticMode::geometric;
  if (name == "surfel") return SemanticMode::surfel;
  if (name == "frame") return SemanticMode::frame;
  throw std::invalid_argument("unknown semantic mode '" + std::string(name) +
                              "' (segment, geometric, surfel or frame)");
}

const char* mode_name(SemanticMode mode) {
  switch (mode) {
    case SemanticMode::segment: return "segment";
    case SemanticMode::geometric: return "geometric";
    case SemanticMode::surfel: return "surfel";
    case SemanticMode::frame: return "frame";
  }
  return "?";
}

SemanticMapping::SemanticMapping(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics,
                                 std::uint32_t surfel_capacity, SemanticConfig config)
    : config_(config),
      size_(size),
      cells_{size.width / config.cell, size.height / config.cell},
      intrinsics_(intrinsics),
      geometric_edges_(ctx),
      semantic_edges_(ctx),
      components_(ctx),
      label_write_(ctx, config.max_label_confidence),
      fusion_(ctx, config.cell),
      render_(ctx),
      table_(config.label_capacity),
      probabilities_(ctx, config.label_capacity, config.classes),
      view_(ctx, size, intrinsics),
      prob_(ctx, std::size_t{cells_.pixels()} * config.classes, "semantic S~"),
      geometric_(ctx, size.pixels(), "geometric edges"),
      filtered_(ctx, cells_.pixels(), "class map (filtered)"),
      edges_(ctx, size.pixels(), "edges B"),
      segments_(ctx, size.pixels(), "frame segments", gpu::MemoryUse::readback),
      area_(ctx, size.pixels(), "segment areas", gpu::MemoryUse::readback),
      rendered_(ctx, size.pixels(), "rendered labels", gpu::MemoryUse::readback),
      frame_labels_(ctx, size.pixels(), "frame labels"),
      resolve_(ctx, config.label_capacity, "label resolve"),
      holders_(ctx, config.label_capacity, "label holders", gpu::MemoryUse::readback),
      classes_(ctx, size.pixels(), "class map", gpu::MemoryUse::readback),
      class_prob_(ctx, size.pixels(), "class probability", gpu::MemoryUse::readback),
      stream_(ctx),
      stats_(config.warmup_frames) {
  if (size.width % config.cell || size.height % config.cell)
    throw std::invalid_argument("semantic mapping: image " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " is not a whole number of CNN cells");
  if (config.mode == SemanticMode::surfel) surfel_fusion_.emplace(ctx, surfel_capacity, config.classes, config.cell);
  upload_resolve();
}

void SemanticMapping::upload_resolve() {
  std::vector<std::uint32_t> resolve(config_.label_capacity);
  for (std::uint32_t l = 0; l < config_.label_capacity; ++l) resolve[l] = table_.find(l);
  resolve_.upload(resolve);
}

void SemanticMapping::follow_compaction(gpu::CommandStream& s, slam::SurfelMap& map) {
  const std::uint64_t done = map.compactions();
  if (done == compactions_seen_) return;
  // Per-surfel data can only follow the latest compaction: process() must see every one.
  if (done != compactions_seen_ + 1)
    throw std::logic_error("semantic mapping: the surfel map compacted " + std::to_string(done - compactions_seen_) +
                           " times since the last frame");
  compactions_seen_ = done;
  if (surfel_fusion_) surfel_fusion_->record_compact(s, map.remap(), map.remap_count());
}

void SemanticMapping::process(const slam::FrameLevel& frame, cnn::TensorView prob, const gpu::Buffer& cnn_classes,
                              slam::SurfelMap& map, const glm::mat4& world_to_camera, bool fused,
                              std::optional<gpu::TimelinePoint> cnn_done) {
  if (frame.size != size_) throw std::invalid_argument("semantic mapping: frame size differs from its own");
  const std::size_t prob_bytes = prob_.raw().bytes();
  if (prob.bytes < prob_bytes || cnn_classes.bytes() < cells_.pixels() * 4)
    throw std::invalid_argument("semantic mapping: the CNN output is not " + std::to_string(config_.classes) + " x " +
                                std::to_string(cells_.width) + "x" + std::to_string(cells_.height));
  ++frame_;
  cnn_done_ = cnn_done;
  stream_.begin();
  follow_compaction(stream_, map);
  stream_.copy(*prob.buffer, prob_, prob_bytes, prob.offset, 0);
  stream_.copy(cnn_classes, filtered_, cells_.pixels() * 4);  // frame mode's class map; overwritten below
  if (config_.mode == SemanticMode::frame) {
    submit_and_wait();
    return;
  }
  if (config_.mode == SemanticMode::surfel) {
    run_surfel_mode(map, world_to_camera, fused);
    return;
  }
  run_segment_mode(frame, cnn_classes, map, world_to_camera, fused);
}

void SemanticMapping::submit_and_wait() {
  if (cnn_done_) {
    const gpu::TimelinePoint waits[] = {*cnn_done_};
    cnn_done_.reset();
    stream_.submit(waits);
  } else {
    stream_.submit();
  }
  stream_.wait();
}

void SemanticMapping::run_surfel_mode(slam::SurfelMap& map, const glm::mat4& world_to_camera, bool fused) {
  if (fused) {
    stream_.begin_stage("rendered label map");
    map.record_render(stream_, view_, world_to_camera, 0.0f, config_.render_footprint_px);
    stream_.end_stage();
    stream_.begin_stage("probability fusion");
    surfel_fusion_->record_update(stream_, map.surfels(), map.counts().surfels, view_.depth, prob_, world_to_camera,
                                  intrinsics_, size_);
    stream_.end_stage();
  }
  submit_and_wait();
  stats_.add_frame(stream_.timings());
}

void SemanticMapping::run_segment_mode(const slam::FrameLevel& frame, const gpu::Buffer& cnn_classes,
                                       slam::SurfelMap& map, const glm::mat4& world_to_camera, bool fused) {
  // 1. Frame segments and the map's labels at T_t (paper Table 3 rows, as GPU stages).
  stream_.begin_stage("geometric edge map");
  geometric_edges_.record(stream_, frame.vertices, frame.normals, geometric_, size_, config_.edges);
  stream_.end_stage();
  stream_.begin_stage("segmentation improvement");
  semantic_edges_.record(stream_, geometric_, cnn_classes, filtered_, edges_, size_, cells_,
                         config_.mode == SemanticMode::segment);
  components_.record(stream_, edges_, segments_, area_, size_);
  stream_.end_stage();
  if (fused) {
    stream_.begin_stage("rendered label map");
    map.record_render(stream_, view_, world_to_camera, 0.0f, config_.render_footprint_px);
    render_.record_label_map(stream_, view_.index, map.surfels(), resolve_, rendered_, size_, config_.label_capacity);
    stream_.end_stage();
  }
  submit_and_wait();
  std::vector<gpu::StageTime> times = stream_.timings();
  if (!fused) {
    stats_.add_frame(times);
    return;
  }

  // 2. Propagation and merging on the host (Tateno et al. 2015).
  const auto t0 = std::chrono::steady_clock::now();
  const auto segments = segments_.download();
  const auto area = area_.download();
  const auto rendered = rendered_.download();
  const auto result = segment::propagate_labels(segments, area, rendered, size_, table_, config_.propagation);
  counts_.frame_segments = result.propagated + result.created + result.refused;
  counts_.merges += result.merges.size();
  counts_.labels_refused = table_.refused();
  apply_merges(result.merges);
  frame_labels_.upload(result.pixel_labels);
  upload_resolve();
  times.push_back({"label propagation (host)",
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()});

  // 3. Surfels take their segment's label; L after the update; probability fusion (eqs. 5–8).
  stream_.begin();
  stream_.begin_stage("map update");
  label_write_.record_write(stream_, map.surfels(), map.counts().surfels, view_.depth, frame_labels_, world_to_camera,
                            intrinsics_, size_, config_.label_capacity);
  stream_.end_stage();
  stream_.begin_stage("rendered label map");
  render_.record_label_map(stream_, view_.index, map.surfels(), resolve_, rendered_, size_, config_.label_capacity);
  stream_.end_stage();
  stream_.begin_stage("probability fusion");
  fusion_.record(stream_, rendered_, prob_, probabilities_, size_, table_.high_water());
  stream_.end_stage();
  const bool recycle_now = config_.recycle_interval > 0 && frame_ % config_.recycle_interval == 0;
  if (recycle_now)
    label_write_.record_histogram(stream_, map.surfels(), map.counts().surfels, holders_, config_.label_capacity);
  submit_and_wait();
  times.insert(times.end(), stream_.timings().begin(), stream_.timings().end());
  stats_.add_frame(times);
  if (recycle_now) recycle();
  counts_.labels = table_.live();
}

void SemanticMapping::edit_probabilities(
    const std::function<void(std::vector<float>& P, std::vector<float>& gamma)>& edit) {
  auto P = probabilities_.probabilities().download();
  auto gamma = probabilities_.confidence().download();
  edit(P, gamma);
  probabilities_.probabilities().upload(P);
  probabilities_.confidence().upload(gamma);
}

void SemanticMapping::apply_merges(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& merges) {
  if (merges.empty()) return;
  // Merges are rare (a few per frame at most): Γ-weighted on a host copy of the table.
  edit_probabilities([&](std::vector<float>& P, std::vector<float>& gamma) {
    for (const auto& [survivor, absorbed] : merges)
      semantic::merge_labels_cpu(P, gamma, config_.classes, survivor, absorbed);
  });
}

void SemanticMapping::recycle() {
  const auto freed = table_.recycle(holders_.download());
  if (freed.empty()) return;
  counts_.recycled += freed.size();
  edit_probabilities([&](std::vector<float>& P, std::vector<float>& gamma) {
    for (const std::uint32_t l : freed) {  // a reused id starts as a new label: P = 0, Γ = 0
      std::fill_n(P.begin() + std::size_t{l} * config_.classes, config_.classes, 0.0f);
      gamma[l] = 0.0f;
    }
  });
  upload_resolve();
}

std::vector<std::uint8_t> SemanticMapping::class_map(slam::SurfelMap& map, const glm::mat4& world_to_camera) {
  if (config_.mode == SemanticMode::frame) return upsample_classes(filtered_.download(), cells_, size_);
  stream_.begin();
  map.record_render(stream_, view_, world_to_camera, 0.0f, config_.render_footprint_px);
  if (config_.mode == SemanticMode::surfel) {
    surfel_fusion_->record_class_map(stream_, view_.index, map.surfels(), classes_, class_prob_, size_);
  } else {
    render_.record_label_map(stream_, view_.index, map.surfels(), resolve_, rendered_, size_, config_.label_capacity);
    render_.record_class_map(stream_, rendered_, probabilities_, classes_, class_prob_, size_);
  }
  submit_and_wait();
  return download_classes();
}

std::vector<std::uint8_t> SemanticMapping::download_classes() {
  const auto c = classes_.download();
  return {c.begin(), c.end()};
}

std::vector<std::uint32_t> SemanticMapping::label_map(slam::SurfelMap& map, const glm::mat4& world_to_camera) {
  stream_.begin();
  map.record_render(stream_, view_, world_to_camera, 0.0f, config_.render_footprint_px);
  render_.record_label_map(stream_, view_.index, map.surfels(), resolve_, rendered_, size_, config_.label_capacity);
  submit_and_wait();
  return rendered_.download();
}

std::pair<std::vector<std::uint8_t>, std::vector<float>> SemanticMapping::surfel_classes(slam::SurfelMap& map) {
  auto s = surfel_semantics(map);
  return {std::move(s.classes), std::move(s.confidence)};
}

SurfelSemantics SemanticMapping::surfel_semantics(slam::SurfelMap& map) {
  SurfelSemantics out;
  out.surfels = map.download();
  const std::size_t count = out.surfels.size();
  out.labels.assign(count, kNone);
  out.classes.assign(count, 0);
  out.confidence.assign(count, 0.0f);
  const std::uint32_t n = config_.classes;
  auto argmax = [&](std::span<const float> p, std::size_t i) {
    for (std::uint32_t c = 0; c < n; ++c)
      if (p[c] > out.confidence[i]) out.confidence[i] = p[c], out.classes[i] = static_cast<std::uint8_t>(c);
  };
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t held = shader::surfel_label_decode(out.surfels[i].label_created.x);
    if (held != kNone && table_.in_use(held)) out.labels[i] = table_.find(held);
  }
  if (config_.mode == SemanticMode::surfel) {
    const auto P = surfel_fusion_->probabilities().download();
    const auto stamps = surfel_fusion_->stamps().download();
    for (std::size_t i = 0; i < count; ++i)
      if (stamps[i] == out.surfels[i].label_created.y + 1) argmax(std::span(P).subspan(i * n, n), i);
  } else if (config_.mode != SemanticMode::frame) {
    const auto P = probabilities_.probabilities().download();
    const auto gamma = probabilities_.confidence().download();
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t l = out.labels[i];
      if (l != kNone && gamma[l] > 0.0f) argmax(std::span(P).subspan(std::size_t{l} * n, n), i);
    }
  }
  return out;
}

std::size_t SemanticMapping::prob_bytes_segment() const {
  return std::size_t{table_.live()} * (config_.classes + 1) * sizeof(float);
}

std::size_t SemanticMapping::prob_bytes_surfel(std::uint32_t surfels) const {
  return std::size_t{surfels} * config_.classes * sizeof(float);
}

}  // namespace semap::pipeline
