#include "pipeline/semantic_stage.hpp"

#include "semantic/frame_only_fusion.hpp"

#include <stdexcept>
#include <string>

namespace semap::pipeline {

SemanticStage::SemanticStage(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t classes,
                             std::uint32_t surfel_capacity, SemanticConfig config)
    : config_(config),
      size_(size),
      cells_{config.fusion.cell ? size.width / config.fusion.cell : 0, config.fusion.cell ? size.height / config.fusion.cell : 0},
      classes_(classes),
      fusion_(semantic::make_fusion(ctx, size, intrinsics, classes, surfel_capacity, config.fusion)),
      prob_(ctx, std::size_t{cells_.pixels()} * classes, "semantic S~"),
      cnn_classes_(ctx, cells_.pixels(), "CNN classes (frame view)", gpu::MemoryUse::readback),
      stream_(ctx),
      stats_(config.warmup_frames) {
  if (fusion_->needs_segments())
    segmenter_.emplace(ctx, size, cells_,
                       segment::SegmenterConfig{
                           .edges = config.edges,
                           .semantic = {.use_semantic = config.fusion.mode != semantic::FusionMode::geometric,
                                        .min_confidence = config.semantic_edge_confidence}});
}

void SemanticStage::submit_and_wait() {
  if (cnn_done_) {
    const gpu::TimelinePoint waits[] = {*cnn_done_};
    cnn_done_.reset();
    stream_.submit(waits);
  } else {
    stream_.submit();
  }
  stream_.wait();
}

void SemanticStage::process(const slam::FrameLevel& frame, cnn::TensorView prob, const gpu::Buffer& cnn_classes,
                            slam::SurfelMap& map, const glm::mat4& world_to_camera, bool fused,
                            std::optional<gpu::TimelinePoint> cnn_done, const slam::RenderedView* view) {
  if (frame.size != size_) throw std::invalid_argument("semantic stage: frame size differs from its own");
  const std::size_t prob_bytes = prob_.raw().bytes();
  if (prob.bytes < prob_bytes || cnn_classes.bytes() < cells_.pixels() * 4)
    throw std::invalid_argument("semantic stage: the CNN output is not " + std::to_string(classes_) + " x " +
                                std::to_string(cells_.width) + "x" + std::to_string(cells_.height));
  cnn_done_ = cnn_done;
  const semantic::FusionFrame f{.prob = prob_,
                                .cnn_classes = cnn_classes,
                                .segmenter = segmenter_ ? &*segmenter_ : nullptr,
                                .map = map,
                                .world_to_camera = world_to_camera,
                                .fused = fused,
                                .view = view};
  stream_.begin();
  stream_.copy(*prob.buffer, prob_, prob_bytes, prob.offset, 0);
  stream_.copy(cnn_classes, cnn_classes_, cells_.pixels() * 4);
  if (segmenter_) segmenter_->record(stream_, frame.vertices, frame.normals, cnn_classes, prob_, classes_);
  fusion_->record(stream_, f);
  submit_and_wait();
  std::vector<gpu::StageTime> times = stream_.timings();
  if (fusion_->host_step(f, times)) {
    stream_.begin();
    fusion_->record_second(stream_, f);
    submit_and_wait();
    times.insert(times.end(), stream_.timings().begin(), stream_.timings().end());
  }
  fusion_->finish(f);
  stats_.add_frame(times);
}

std::vector<std::uint8_t> SemanticStage::class_map(slam::SurfelMap& map, const glm::mat4& world_to_camera) {
  stream_.begin();
  fusion_->record_class_map(stream_, map, world_to_camera);
  submit_and_wait();
  return fusion_->read_class_map();
}

std::vector<std::uint8_t> SemanticStage::network_classes() {
  return semantic::upsample_classes(cnn_classes_.download(), cells_, size_);
}

semantic::ClassView SemanticStage::frame_view(slam::SurfelMap& map, const glm::mat4& world_to_camera) {
  return semantic::with_network_fallback(class_map(map, world_to_camera), network_classes());
}

std::vector<std::uint32_t> SemanticStage::label_map(slam::SurfelMap& map, const glm::mat4& world_to_camera) {
  stream_.begin();
  fusion_->record_label_map(stream_, map, world_to_camera);
  submit_and_wait();
  return fusion_->read_label_map();
}

}  // namespace semap::pipeline
