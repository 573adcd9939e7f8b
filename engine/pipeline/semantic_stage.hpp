// The semantic half of the per-frame flow (DESIGN.md, paper Fig. 2): after SLAM has fused frame
// t at pose T_t and the CNN has produced S̃ for it, the segmenter cuts the frame into segments
// (when the fusion mode uses them) and the fusion mode brings S̃ into the map. This is the one
// place that submits the semantic work: the segmenter and the fusion only record, and the
// fusion's host step (label propagation) runs here between its two submissions.
#pragma once

#include "cnn/layers.hpp"
#include "gpu/command_stream.hpp"
#include "gpu/stage_statistics.hpp"
#include "gpu/timeline.hpp"
#include "segment/segmenter.hpp"
#include "semantic/class_view.hpp"
#include "semantic/fusion.hpp"
#include "slam/preprocess.hpp"
#include "slam/surfel_map.hpp"

#include <memory>
#include <optional>

namespace semap::pipeline {

struct SemanticConfig {
  semantic::FusionConfig fusion{};
  segment::GeometricEdgeConfig edges{};
  float semantic_edge_confidence = segment::SemanticEdgeConfig{}.min_confidence;  // segment/semantic_edges.hpp
  std::size_t warmup_frames = 0;  // left out of the stage medians (Pipeline uses SLAM's)
};

class SemanticStage {
public:
  // classes: N, the CNN's output channels.
  SemanticStage(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t classes,
                std::uint32_t surfel_capacity, SemanticConfig config = {});

  // Frame t: `frame` is SLAM's level 0 of this frame, `prob` the CNN's S̃ (N × cells floats) and
  // `cnn_classes` its argmax per cell; `fused` whether SLAM fused the frame at world_to_camera.
  // cnn_done: where the CNN's output is ready when it was submitted but not waited for; the
  // frame's first submission waits for it on the device. view: SLAM's label view of this frame
  // (slam::DenseSlam::label_view), used where it is the rendering the fusion needs.
  void process(const slam::FrameLevel& frame, cnn::TensorView prob, const gpu::Buffer& cnn_classes,
               slam::SurfelMap& map, const glm::mat4& world_to_camera, bool fused,
               std::optional<gpu::TimelinePoint> cnn_done = std::nullopt, const slam::RenderedView* view = nullptr);

  // The class per pixel (0 = unknown) seen from world_to_camera — of the map, or in frame mode
  // of the last CNN output; for evaluation right after process() and for pictures.
  std::vector<std::uint8_t> class_map(slam::SurfelMap& map, const glm::mat4& world_to_camera);
  // The view of the frame just processed (world_to_camera its pose): the map's classes, and the
  // network's classes of that frame where the map has none, marked as such (semantic/class_view.hpp).
  semantic::ClassView frame_view(slam::SurfelMap& map, const glm::mat4& world_to_camera);
  // The network's class per pixel of the last frame processed (its cells upsampled to the image).
  std::vector<std::uint8_t> network_classes();
  // The segment label per pixel (segment::LabelTable::kNone where none) from world_to_camera.
  std::vector<std::uint32_t> label_map(slam::SurfelMap& map, const glm::mat4& world_to_camera);
  // The live surfels with their labels, classes and class probabilities.
  semantic::SurfelSemantics surfel_semantics(slam::SurfelMap& map) { return fusion_->surfel_semantics(map); }

  semantic::MapFusion& fusion() { return *fusion_; }
  const semantic::MapFusion& fusion() const { return *fusion_; }
  const semantic::FusionCounts& counts() const { return fusion_->counts(); }
  const gpu::StageStatistics& stage_statistics() const { return stats_; }
  const SemanticConfig& config() const { return config_; }
  std::uint32_t classes() const { return classes_; }

private:
  // Submits the recording and waits for it; the frame's first submission also waits for the CNN.
  void submit_and_wait();

  SemanticConfig config_;
  ImageSize size_, cells_;
  std::uint32_t classes_;
  std::unique_ptr<semantic::MapFusion> fusion_;
  std::optional<segment::Segmenter> segmenter_;  // when the fusion uses frame segments
  gpu::TypedBuffer<float> prob_;                 // this frame's S̃ (the CNN may go on to the next)
  gpu::TypedBuffer<std::uint32_t> cnn_classes_;  // this frame's argmax per cell, for frame_view
  gpu::CommandStream stream_;
  std::optional<gpu::TimelinePoint> cnn_done_;   // until the frame's first submission
  gpu::StageStatistics stats_;
};

}  // namespace semap::pipeline
