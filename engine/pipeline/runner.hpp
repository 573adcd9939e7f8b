// A run of the whole pipeline over a frame source, as a program runs it: every frame through
// pipeline::Pipeline (every stage on every frame), the semantic evaluation of labelled frames,
// and robustness: an unreadable frame is skipped with a warning (the run stops after too many
// in a row), tracking loss and a full surfel map or label table are warned about once (and
// stop the run where the configuration asks), and any other error, device loss included, ends
// the run with a warning instead of an exception, so that what was built so far can still be
// written (pipeline/results.hpp). A stop flag (set by a signal handler) ends the run between frames.
#pragma once

#include "export/trajectory.hpp"
#include "pipeline/evaluation.hpp"
#include "pipeline/pipeline.hpp"
#include "export/run_stats.hpp"

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>

namespace semap::pipeline {

struct RunnerConfig {
  PipelineConfig pipeline{};
  bool gt_start = true;              // start at the first frame's ground-truth pose when it has one
  bool gt_poses = false;             // fuse at ground-truth poses (mapping with known poses)
  std::size_t eval_every = 1;        // evaluate every n-th labelled frame (0: never)
  std::size_t eval_until = 0;        // evaluate only frames with a smaller index (0: no limit)
  std::size_t max_bad_frames = 10;   // unreadable or refused frames in a row before the run stops
  std::size_t max_lost_frames = 0;   // tracking failures in a row before the run stops (0: never)
  bool stop_when_full = false;       // stop once the surfel map or the label table refuses entries
  std::size_t max_kept_warnings = 200;
};

enum class StopReason { completed, interrupted, unreadable_input, tracking_lost, map_full, error };
const char* stop_reason_name(StopReason reason);

// After each processed frame, for progress lines.
struct Progress {
  std::size_t frame = 0;       // the source's frame index
  std::size_t processed = 0, skipped = 0;
  std::optional<std::size_t> remaining;  // frames left in the source, when known
  double fps = 0;              // recent frames per second of the whole loop
  bool tracked = false;
  std::uint32_t tracking_failures = 0, surfels = 0, labels = 0;
};

class Runner {
public:
  // Pull mode: run() reads the frames from `source`.
  Runner(gpu::Context& ctx, io::FrameSource& source, RunnerConfig config = {});
  // Push mode: the caller hands over its frames one by one with feed() (a program with frames of
  // its own, the Python module); `description` names the input in the stats.
  Runner(gpu::Context& ctx, const io::Intrinsics& intrinsics, std::string description, RunnerConfig config = {});

  // Warnings (also kept for the stats); default: "semap: warning: ..." on stderr.
  std::function<void(const std::string&)> on_warning;
  std::function<void(const Progress&)> on_progress;
  // After every processed frame (intermediate views, per-frame logs); an exception it throws is
  // turned into a warning.
  std::function<void(Pipeline&, const io::Frame&, const FrameReport&)> on_frame;
  // Optional: a frame's network output from an earlier pass over the same input, used instead of
  // running the network (Pipeline::process); null for frames it does not have.
  std::function<const NetworkOutput*(const io::Frame&)> given_network;

  // Runs to the end of the source, until *stop becomes true (checked before each frame) or a
  // stop condition. Throws only when the pipeline cannot be built for the first frame (and
  // std::logic_error for a runner in push mode).
  StopReason run(const std::atomic<bool>* stop = nullptr);

  // Builds the pipeline now, starting at `initial_pose` (else the first frame builds it, at its
  // ground-truth pose where RunnerConfig::gt_start asks for it). Throws std::logic_error when built.
  void start(const Eigen::Isometry3d& initial_pose);
  // Push mode: one frame through the pipeline with the bookkeeping of run() (trajectory,
  // evaluation, warnings, stop conditions, on_frame). Unlike run(), errors are not turned into
  // warnings: FrameRejected and any engine exception reach the caller and nothing is recorded
  // for that frame. A stop condition sets stop_reason() but refuses no later frame.
  FrameReport feed(const io::Frame& frame);

  void warn(const std::string& message);

  Pipeline* pipeline() { return pipeline_.get(); }  // null until the first frame arrived
  // False after an error that may have left the device unusable (device loss).
  bool device_usable() const { return device_usable_; }
  const exporter::Trajectory& trajectory() const { return trajectory_; }      // one pose per processed frame
  const exporter::Trajectory& ground_truth() const { return ground_truth_; }  // frames with a known pose
  const std::vector<Eigen::Isometry3d>& poses() const { return poses_; }
  const SemanticEvaluation& evaluation() const { return evaluation_; }
  StopReason stop_reason() const { return reason_; }
  gpu::Context& context() { return ctx_; }
  const RunnerConfig& config() const { return config_; }

  // The figures so far (host-side only: safe after device loss).
  exporter::RunStats stats() const;

private:
  void build_pipeline(const io::Frame& first);
  std::optional<Eigen::Isometry3d> known_pose(const io::Frame& frame);
  // One frame through the pipeline; false when the run must stop.
  bool process(const io::Frame& frame, std::chrono::steady_clock::time_point started);
  // The books of a processed frame (trajectory, tracking loss, capacity); false when a stop
  // condition was met.
  bool record(const io::Frame& frame, const FrameReport& report);
  // After the evaluation: on_frame, the recent frame rate and on_progress.
  void after_frame(const io::Frame& frame, const FrameReport& report, std::chrono::steady_clock::time_point started);
  void check_capacity(std::size_t frame);
  // A frame's work failed: warns, ends the run with StopReason::error, returns false (stop).
  bool stop_on_error(const std::string& message, bool device_lost);

  gpu::Context& ctx_;
  io::FrameSource* source_ = nullptr;  // null in push mode
  io::Intrinsics intrinsics_;
  std::string description_;
  RunnerConfig config_;
  std::unique_ptr<Pipeline> pipeline_;
  SemanticEvaluation evaluation_;
  exporter::Trajectory trajectory_, ground_truth_;
  std::vector<Eigen::Isometry3d> poses_;
  StopReason reason_ = StopReason::completed;
  bool device_usable_ = true;
  std::size_t processed_ = 0, skipped_ = 0, bad_streak_ = 0, lost_streak_ = 0, lost_episodes_ = 0;
  bool warned_surfels_full_ = false, warned_labels_full_ = false, warned_no_gt_pose_ = false;
  double wall_s_ = 0, recent_frame_s_ = 0;
  std::vector<std::string> warnings_;
  std::size_t warnings_total_ = 0;
};

}  // namespace semap::pipeline
