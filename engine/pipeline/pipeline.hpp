// The per-frame flow of DESIGN.md as one object a program embeds: dense SLAM, the Low-Res Net
// and the semantic stage (segmentation and segment-wise fusion, or one of the comparison modes)
// on every frame.
// The CNN is recorded on its own queue when the device offers a second compute queue, so it
// runs while SLAM tracks and fuses (the paper's concurrent branches); with one queue the two
// are submitted one after the other on it. The CNN's submission signals a timeline semaphore
// that the semantic stage's first submission waits for on the device, so the host never blocks
// on the CNN: it records the semantic work while the CNN may still run.
#pragma once

#include "cnn/embedded_model.hpp"
#include "cnn/network.hpp"
#include "gpu/stage_statistics.hpp"
#include "gpu/timeline.hpp"
#include "io/frame_source.hpp"
#include "pipeline/semantic_stage.hpp"
#include "slam/dense_slam.hpp"
#include "slam/tracker.hpp"  // slam::to_glm

#include <Eigen/Geometry>

#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

namespace semap::pipeline {

struct PipelineConfig {
  slam::SlamConfig slam{};
  SemanticConfig semantic{};
  std::filesystem::path model;  // .onnx; empty: the shipped (embedded) model
  bool separate_queues = true;  // CNN on a second queue when the device has one
  // SLAM draws the segment-wise fusion's label view with its model maps, in one pass over the
  // surfels, and the fusion reads it (slam::SlamConfig::label_view_footprint_px); false: the
  // fusion draws the map itself (the same label maps, one more pass; for comparison).
  bool share_label_view = true;
};

// A frame Pipeline::process refused before recording anything for it (wrong size or pixel
// type): the caller may skip it and go on. Any other exception means the frame failed midway.
struct FrameRejected : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct FrameReport {
  std::size_t frame = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // camera-to-world
  bool tracked = false, fused = false;
  bool recovered = false;        // tracked by the second attempt (slam::FrameResult::recovered)
  std::string tracking_failure;  // why tracking was rejected, empty when tracked
  double wall_ms = 0;
};

// One frame's network output as the semantic stage reads it: S̃ (N × cells floats, NCHW) and its
// argmax per cell. The network is deterministic, so the output of a frame is the same on every
// pass over the same input: a benchmark that maps a room once per mode keeps the first pass's
// outputs and gives them to the later passes instead of running the network again.
struct NetworkOutput {
  std::vector<float> prob;
  std::vector<std::uint32_t> labels;
};

class Pipeline {
public:
  Pipeline(gpu::Context& ctx, const io::Intrinsics& intrinsics, PipelineConfig config = {},
           const Eigen::Isometry3d& initial_pose = Eigen::Isometry3d::Identity());

  // One frame (rgb CV_8UC3 RGB, depth CV_32F metres at the pipeline's size). known_pose: fuse at
  // it instead of the tracked pose (mapping with ground-truth poses).
  // given: this frame's network output from an earlier pass (network_output()), used instead of
  // running the network; its sizes must be the network's.
  FrameReport process(const io::Frame& frame, const std::optional<Eigen::Isometry3d>& known_pose = std::nullopt,
                      const NetworkOutput* given = nullptr);
  // The network output of the frame just processed.
  NetworkOutput network_output();

  // The class per pixel (0 unknown) seen from camera_to_world, as the evaluation protocol reads it.
  std::vector<std::uint8_t> class_map(const Eigen::Isometry3d& camera_to_world);
  // The view of the frame just processed, at its pose: the map's classes, and the network's
  // classes of that frame where the map has no surface, marked (semantic/class_view.hpp).
  semantic::ClassView frame_view(const Eigen::Isometry3d& camera_to_world);
  // The segment label per pixel (segment::LabelTable::kNone where none) seen from camera_to_world.
  std::vector<std::uint32_t> label_map(const Eigen::Isometry3d& camera_to_world);
  // The map's live surfels with their labels, classes and class probabilities.
  semantic::SurfelSemantics surfel_semantics() { return semantic_.surfel_semantics(slam_.map()); }

  slam::DenseSlam& slam() { return slam_; }
  const slam::DenseSlam& slam() const { return slam_; }
  cnn::Network& network() { return network_; }
  SemanticStage& semantic() { return semantic_; }
  const SemanticStage& semantic() const { return semantic_; }
  ImageSize size() const { return size_; }
  glm::vec4 intrinsics() const { return intrinsics_; }  // fx, fy, cx, cy
  bool two_queues() const { return cnn_queue_ != 0; }
  // Median GPU ms per stage over frames (SLAM, CNN and semantic stages, after warm-up).
  std::map<std::string, double> stage_medians() const;
  // GPU ms per stage of the last frame processed (warm-up frames included).
  std::map<std::string, double> last_stage_ms() const;
  const std::vector<FrameReport>& reports() const { return reports_; }

private:
  ImageSize size_;
  glm::vec4 intrinsics_;
  slam::DenseSlam slam_;
  cnn::Network network_;
  SemanticStage semantic_;
  std::size_t cnn_queue_;
  gpu::CommandStream cnn_stream_;
  gpu::TimelineSemaphore cnn_timeline_;  // value n: frame n's CNN output is written
  std::uint64_t cnn_frames_ = 0;
  gpu::StageStatistics cnn_stats_;
  std::vector<FrameReport> reports_;
};

}  // namespace semap::pipeline
