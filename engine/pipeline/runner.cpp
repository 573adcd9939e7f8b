#include "pipeline/runner.hpp"

#include "base/classes.hpp"

#include "gpu/vk_check.hpp"

#include <chrono>
#include <cmath>
#include <iostream>

namespace semap::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

// Tracking that breaks down again and again would flood the warnings: the first losses are told.
constexpr std::size_t kReportedEpisodes = 5;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string frame_text(const io::Frame& f) {
  return "frame " + std::to_string(f.index) + (f.name.empty() ? "" : " (" + f.name + ")");
}

}  // namespace

const char* stop_reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::completed: return "completed";
    case StopReason::interrupted: return "interrupted";
    case StopReason::unreadable_input: return "unreadable input";
    case StopReason::tracking_lost: return "tracking lost";
    case StopReason::map_full: return "map full";
    case StopReason::error: return "error";
  }
  return "?";
}

Runner::Runner(gpu::Context& ctx, io::FrameSource& source, RunnerConfig config)
    : ctx_(ctx), source_(&source), intrinsics_(source.intrinsics()), config_(std::move(config)),
      evaluation_(config_.eval_every, std::uint32_t(class_count), config_.eval_until) {
  // The source knows whether its colour may join tracking (slam::SlamConfig::depth_registered).
  config_.pipeline.slam.depth_registered = source.depth_registered();
}

Runner::Runner(gpu::Context& ctx, const io::Intrinsics& intrinsics, std::string description, RunnerConfig config)
    : ctx_(ctx), intrinsics_(intrinsics), description_(std::move(description)), config_(std::move(config)),
      evaluation_(config_.eval_every, std::uint32_t(class_count), config_.eval_until) {}

void Runner::warn(const std::string& message) {
  ++warnings_total_;
  if (warnings_.size() < config_.max_kept_warnings) warnings_.push_back(message);
  if (on_warning) on_warning(message);
  else std::cerr << "semap: warning: " << message << "\n";
}

void Runner::start(const Eigen::Isometry3d& initial_pose) {
  if (pipeline_) throw std::logic_error("runner: the pipeline is already built");
  pipeline_ = std::make_unique<Pipeline>(ctx_, intrinsics_, config_.pipeline, initial_pose);
}

void Runner::build_pipeline(const io::Frame& first) {
  start(config_.gt_start && first.gt_pose ? *first.gt_pose : Eigen::Isometry3d::Identity());
}

StopReason Runner::run(const std::atomic<bool>* stop) {
  if (!source_) throw std::logic_error("runner: run() needs a frame source (this runner is fed frames)");
  const auto t_run = Clock::now();
  reason_ = StopReason::completed;
  while (true) {
    if (stop && stop->load()) {
      reason_ = StopReason::interrupted;
      break;
    }
    const auto t0 = Clock::now();
    std::optional<io::Frame> frame;
    try {
      frame = source_->next();
    } catch (const io::IoError& e) {
      ++skipped_;
      warn(std::string("skipping an unreadable frame: ") + e.what());
      if (++bad_streak_ >= config_.max_bad_frames) {
        warn(std::to_string(bad_streak_) + " unreadable frames in a row: stopping");
        reason_ = StopReason::unreadable_input;
        break;
      }
      continue;
    } catch (const std::exception& e) {
      warn(std::string("reading the input failed: ") + e.what() + ": stopping");
      reason_ = StopReason::error;
      break;
    }
    if (!frame) break;
    if (!pipeline_) build_pipeline(*frame);
    if (!process(*frame, t0)) break;
  }
  wall_s_ += seconds_since(t_run);
  return reason_;
}

bool Runner::stop_on_error(const std::string& message, bool device_lost) {
  if (device_lost) device_usable_ = false;  // nothing more may be read back from the device
  warn(message + ": stopping");
  reason_ = StopReason::error;
  return false;
}

std::optional<Eigen::Isometry3d> Runner::known_pose(const io::Frame& frame) {
  if (!config_.gt_poses) return std::nullopt;
  if (!frame.gt_pose && !warned_no_gt_pose_) {
    warn(frame_text(frame) + " has no ground-truth pose: tracking such frames instead of fusing at known poses");
    warned_no_gt_pose_ = true;
  }
  return frame.gt_pose;
}

FrameReport Runner::feed(const io::Frame& frame) {
  const auto t0 = Clock::now();
  if (!pipeline_) build_pipeline(frame);
  FrameReport report;
  try {
    report = pipeline_->process(frame, known_pose(frame), given_network ? given_network(frame) : nullptr);
  } catch (const FrameRejected&) {
    ++skipped_;
    wall_s_ += seconds_since(t0);
    throw;
  } catch (const gpu::DeviceLostError&) {
    device_usable_ = false;
    reason_ = StopReason::error;
    throw;
  }
  record(frame, report);
  try {
    evaluation_.add(*pipeline_, frame, report);
  } catch (const gpu::DeviceLostError&) {
    device_usable_ = false;
    reason_ = StopReason::error;
    throw;
  }
  after_frame(frame, report, t0);
  wall_s_ += seconds_since(t0);
  return report;
}

bool Runner::process(const io::Frame& frame, Clock::time_point started) {
  FrameReport report;
  try {
    report = pipeline_->process(frame, known_pose(frame), given_network ? given_network(frame) : nullptr);
  } catch (const FrameRejected& e) {
    // Refused before anything was recorded (a frame of the wrong size or type): skip it.
    ++skipped_;
    warn(std::string("skipping ") + frame_text(frame) + ": " + e.what());
    if (++bad_streak_ >= config_.max_bad_frames) {
      warn(std::to_string(bad_streak_) + " unusable frames in a row: stopping");
      reason_ = StopReason::unreadable_input;
      return false;
    }
    return true;
  } catch (const gpu::DeviceLostError& e) {
    return stop_on_error("the Vulkan device was lost at " + frame_text(frame) + ": " + e.what(), true);
  } catch (const std::exception& e) {
    return stop_on_error("error at " + frame_text(frame) + ": " + e.what(), false);
  }
  const bool go_on = record(frame, report);
  try {
    evaluation_.add(*pipeline_, frame, report);
  } catch (const gpu::DeviceLostError& e) {
    return stop_on_error("the Vulkan device was lost evaluating " + frame_text(frame) + ": " + e.what(), true);
  } catch (const std::exception& e) {
    return stop_on_error("evaluating " + frame_text(frame) + " failed: " + e.what(), false);
  }
  after_frame(frame, report, started);
  return go_on;
}

bool Runner::record(const io::Frame& frame, const FrameReport& report) {
  ++processed_;
  bad_streak_ = 0;
  trajectory_.push_back({frame.timestamp, report.pose});
  poses_.push_back(report.pose);
  if (frame.gt_pose) ground_truth_.push_back({frame.timestamp, *frame.gt_pose});

  bool go_on = true;
  if (!report.tracked) {
    if (lost_streak_ == 0 && ++lost_episodes_ <= kReportedEpisodes)
      warn("tracking lost at " + frame_text(frame) +
           (report.tracking_failure.empty() ? "" : " (" + report.tracking_failure + ")") +
           ": keeping the last good pose, not fusing until it recovers" +
           (lost_episodes_ == kReportedEpisodes ? " (later losses are only counted in the stats)" : ""));
    ++lost_streak_;
    if (config_.max_lost_frames > 0 && lost_streak_ >= config_.max_lost_frames) {
      warn("tracking lost for " + std::to_string(lost_streak_) + " frames in a row: stopping");
      reason_ = StopReason::tracking_lost;
      go_on = false;
    }
  } else if (lost_streak_ > 0) {
    if (lost_episodes_ <= kReportedEpisodes)
      warn("tracking recovered at " + frame_text(frame) + " after " + std::to_string(lost_streak_) + " lost frames");
    lost_streak_ = 0;
  }
  check_capacity(frame.index);
  if (config_.stop_when_full && go_on && (warned_surfels_full_ || warned_labels_full_)) {
    warn("the map is full: stopping (as asked)");
    reason_ = StopReason::map_full;
    go_on = false;
  }
  return go_on;
}

void Runner::after_frame(const io::Frame& frame, const FrameReport& report, Clock::time_point started) {
  if (on_frame) {
    try {
      on_frame(*pipeline_, frame, report);
    } catch (const std::exception& e) {
      warn("after " + frame_text(frame) + ": " + e.what());
    }
  }
  // Recent frames per second of the whole loop; the first frame (which built the pipeline) is left out.
  if (processed_ > 1) {
    const double dt = seconds_since(started);
    recent_frame_s_ = recent_frame_s_ == 0 ? dt : 0.8 * recent_frame_s_ + 0.2 * dt;
  }
  if (on_progress) {
    Progress p;
    p.frame = frame.index;
    p.processed = processed_;
    p.skipped = skipped_;
    if (source_) p.remaining = source_->size();
    p.fps = recent_frame_s_ > 0 ? 1.0 / recent_frame_s_ : 0.0;
    p.tracked = report.tracked;
    p.tracking_failures = pipeline_->slam().failures();
    p.surfels = pipeline_->slam().map().counts().surfels;
    p.labels = pipeline_->semantic().counts().labels;
    on_progress(p);
  }
}

void Runner::check_capacity(std::size_t frame) {
  const auto& map = pipeline_->slam().map();
  if (!warned_surfels_full_ && map.counts().refused > 0) {
    warned_surfels_full_ = true;
    warn("the surfel map is full (capacity " + std::to_string(map.config().capacity) +
         "): new surfels are refused from frame " + std::to_string(frame) + " on");
  }
  const auto& sem = pipeline_->semantic();
  if (!warned_labels_full_ && sem.counts().labels_refused > 0) {
    warned_labels_full_ = true;
    warn("the label table is full (capacity " + std::to_string(sem.config().fusion.label_capacity) +
         "): new segments get no label from frame " + std::to_string(frame) + " on");
  }
}

exporter::RunStats Runner::stats() const {
  exporter::RunStats s;
  s.source = source_ ? source_->description() : description_;
  s.device = ctx_.info().name;
  s.mode = semantic::mode_name(config_.pipeline.semantic.fusion.mode);
  s.stop_reason = stop_reason_name(reason_);
  s.frames = processed_;
  s.skipped_frames = skipped_;
  s.wall_s = wall_s_;
  s.surfel_capacity = config_.pipeline.slam.map.capacity;
  s.label_capacity = config_.pipeline.semantic.fusion.label_capacity;
  s.warnings = warnings_;
  s.warnings_total = warnings_total_;
  s.device_bytes = ctx_.allocated_bytes();
  if (pipeline_) {
    // fps over the frames after warm-up; a run shorter than that uses all of its frames.
    const auto& reports = pipeline_->reports();
    std::size_t first = config_.pipeline.slam.warmup_frames;
    if (first >= reports.size()) first = 0;
    double ms = 0;
    for (std::size_t i = first; i < reports.size(); ++i) ms += reports[i].wall_ms;
    s.timed_frames = reports.size() - first;
    s.fps = ms > 0 ? 1000.0 * double(s.timed_frames) / ms : 0.0;
    s.stages_ms = pipeline_->stage_medians();
    s.tracking_failures = pipeline_->slam().failures();
    s.tracking_recoveries = pipeline_->slam().recoveries();
    const auto& map = pipeline_->slam().map();
    s.surfels = map.counts().surfels;
    s.surfels_refused = map.counts().refused;
    const auto& sem = pipeline_->semantic();
    s.labels = sem.counts().labels;
    s.labels_refused = sem.counts().labels_refused;
    // The per-surfel figure is what the baseline holds (surfel mode) or would hold for this map:
    // the paper's memory comparison.
    s.prob_bytes_segment = sem.fusion().segment_prob_bytes();
    s.prob_bytes_surfel = semantic::per_surfel_prob_bytes(s.surfels, sem.classes());
  }
  if (ground_truth_.size() >= 3 && trajectory_.size() >= 3) {
    // A figure that is not finite stays: stats.json writes it as null with a warning.
    try {
      s.trajectory = exporter::evaluate(ground_truth_, trajectory_);
    } catch (const std::exception& e) {
      s.warnings.push_back(std::string("no trajectory figures: ") + e.what());
      ++s.warnings_total;
    }
  }
  if (!evaluation_.empty()) {
    s.semantic = evaluation_.summary();
    s.semantic_covered = evaluation_.covered_summary();
  }
  return s;
}

}  // namespace semap::pipeline
