// The dense SLAM loop of one sequence: preprocess, track against the map rendered at the last
// good pose (constant-velocity guess, scaled to the frame interval), fuse when tracking
// succeeded, render the model for the next frame. A frame that fails is tried again from the last
// good pose with a wider search (counted as a recovery when that succeeds); frames that still
// fail keep the last good pose, are not fused and are counted; tracking resumes from the last
// good pose, so it recovers once the camera sees mapped space again.
#pragma once

#include "gpu/stage_statistics.hpp"
#include "slam/preprocess.hpp"
#include "slam/surfel_map.hpp"
#include "slam/tracker.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace semap::slam {

// The tracker configuration of a second attempt at a failed frame (SlamConfig::recovery).
TrackerConfig recovery_tracker();

struct SlamConfig {
  PreprocessConfig preprocess{};
  TrackerConfig tracker{};
  SurfelMapConfig map{};
  // Whether the input's depth is registered to its colour (io::FrameSource::depth_registered).
  // The photometric term (TrackerConfig::rgb_weight, also the recovery tracker's) compares the
  // colour at a depth pixel with the model's: only meaningful where the two images share pixels.
  // With raw depth (7-Scenes: the colour camera a few centimetres away) tracking is geometry-only;
  // with the term on there, 7scenes-a went from 4.95 to 5.97 cm ATE (benchmarks/RESULTS.md).
  bool depth_registered = true;
  // The degeneracy-aware solve (TrackerConfig::degenerate_info, degenerate_ratio) also where the
  // tracker has no photometric term. Off: on geometry alone a weak direction may still be
  // determined by the data (7scenes-a's rotation/translation coupling: 4.95 -> 15.28 cm ATE with
  // the solve there, benchmarks/RESULTS.md issue 14), so only a direction that both terms leave
  // weak is held.
  bool degenerate_without_photometric = false;
  bool constant_velocity = true;
  // With frame timestamps, the constant-velocity guess is the last motion scaled to this frame's
  // interval (TUM's frames are 32–40 ms apart, with drops); without, the last motion as it was.
  bool time_scaled_velocity = true;
  // The interval between unstamped frames (the rolling-shutter correction's velocity,
  // TrackerConfig::rolling_shutter_readout_s).
  double frame_interval_s = 1.0 / 30.0;
  // With a rolling-shutter readout (TrackerConfig::rolling_shutter_readout_s), the frame's points
  // and normals given to fusion are moved to its pose's time first, with the tracked velocity
  // (the same first-order correction as tracking's; on the host, a probe: the surfel fusion
  // kernels are unchanged). Off: the map is fused from the frames as recorded.
  bool deskew_fused_frame = false;
  // A frame whose tracking fails is tried again before it counts as a failure: from the last good
  // pose without the velocity guess, then from the guess, with `recovery` (more iterations, a
  // rotation phase and a wider association at the coarse levels). A frame recovered so is
  // tracked and counted in DenseSlam::recoveries().
  bool recover = true;
  TrackerConfig recovery = recovery_tracker();
  // Model maps for tracking: splat disc radius cap in pixels, 0 = each surfel on its own pixel.
  // Discs make the nearest of several noisy surfels win every pixel they cover, which pulls the
  // model towards the camera (12.7 mm mean point-to-plane offset and 26° median normal error at
  // 2 px on a noisy synthetic frame, 1.3 mm and 0.02° at 0; a 24 mm tracking error one frame
  // later instead of 1.3 mm). The gaps single pixels leave only cost associations.
  float render_footprint_px = 0.0f;
  // Model maps for tracking may blend the surfels within this fraction of the depth behind each
  // pixel's closest one (common/surfel_blend.glsl), which removes what is left of that pull
  // towards the camera. Off (0: the closest surfel alone): on 7scenes-a's first 150 frames 0.01
  // gave 2.22 cm ATE against 2.13 without (benchmarks/RESULTS.md), the bias is no longer what
  // limits the accuracy there.
  float model_blend_rel = 0.0f;
  // Model maps for tracking draw surfels of at least this confidence (α ≈ 1 per observation
  // near the image centre), so single noisy observations do not bias the closest-surfel-wins
  // rendering towards the camera; the first bootstrap_frames draw every surfel.
  float track_min_conf = 1.5f;
  std::uint32_t bootstrap_frames = 3;
  // The tracking model for the next frame drawn at the pose the constant-velocity model predicts
  // for it (this frame's pose times this frame's motion) instead of at this frame's pose: under
  // fast rotation the next frame then finds model surfaces where it looks, not only where this
  // one did. The label view, when on, is drawn at this frame's pose in a second pass.
  bool render_at_prediction = false;
  // A label view drawn with the model maps, in the same pass over the surfels (SurfelMap::
  // SecondView): every surfel of confidence >= label_view_min_conf as a disc capped at this many
  // pixels, at the model maps' pose; negative: none. The pipeline sets it to the semantic stage's
  // rendering (semantic::FusionConfig::render_footprint_px), which then reads it instead of
  // drawing the map a second time at the same pose.
  float label_view_footprint_px = -1.0f;
  float label_view_min_conf = 0.0f;
  std::size_t warmup_frames = 5;     // left out of the stage medians
};

// The configuration as the loop uses it: without the photometric term when the depth is not
// registered to the colour (SlamConfig::depth_registered).
SlamConfig effective_config(SlamConfig config);

struct FrameResult {
  std::uint32_t frame = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // camera-to-world (last good pose on failure)
  bool tracked = false;  // the first frame counts as tracked (it defines the map)
  bool recovered = false;  // tracked by a second attempt after the first failed (SlamConfig::recover)
  bool fused = false;
  TrackResult tracking;
};

class DenseSlam {
public:
  DenseSlam(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, SlamConfig config = {},
            const Eigen::Isometry3d& initial_pose = Eigen::Isometry3d::Identity());

  // One RGB-D frame: depth in metres (0 invalid), colour as RGBA8 words (slam::pack_rgba).
  // With `known_pose` the frame is still tracked (the result reports it) but fused at known_pose,
  // which also becomes the reference for the next frame (mapping with known poses, evaluation).
  // `timestamp` (seconds, the depth's time) scales the constant-velocity guess to the interval.
  FrameResult process(std::span<const float> depth_m, std::span<const std::uint32_t> rgba,
                      const std::optional<Eigen::Isometry3d>& known_pose = std::nullopt,
                      std::optional<double> timestamp = std::nullopt);

  // The next frame's tracking starts from the last good pose moved by `motion` instead of the
  // constant-velocity prediction (once; a probe of where the solve converges from a given start,
  // e.g. the ground truth's motion: bench_slam --gt-motion-guess).
  void set_motion_guess(const Eigen::Isometry3d& motion) { motion_guess_ = motion; }

  std::uint32_t frames() const { return frame_; }
  std::uint32_t failures() const { return failures_; }      // frames whose tracking was rejected
  std::uint32_t recoveries() const { return recoveries_; }  // frames tracked only by the second attempt
  // Tracked frames whose solve left at least one direction at the prediction
  // (TrackerConfig::degenerate_ratio: TrackResult::weak_max > 0).
  std::uint32_t degenerate_frames() const { return degenerate_frames_; }
  const std::vector<Eigen::Isometry3d>& trajectory() const { return trajectory_; }
  const gpu::StageStatistics& stage_statistics() const { return stats_; }
  SurfelMap& map() { return map_; }
  const RenderTarget& model() const { return model_; }  // rendered at model_pose()
  // Where model() was drawn: the last fused pose (SlamConfig::render_at_prediction: the pose
  // predicted from it for the next frame).
  const Eigen::Isometry3d& model_pose() const { return model_pose_; }
  // The label view (SlamConfig::label_view_footprint_px) as last rendered, with the model maps;
  // null when it is off or nothing was rendered yet.
  const RenderedView* label_view() const { return label_view_ ? &*label_view_ : nullptr; }
  const Preprocess& preprocess() const { return preprocess_; }  // the last frame's maps (level 0: full size)
  const SlamConfig& config() const { return config_; }
  gpu::Context& context() { return ctx_; }

  // A picture of the map (surfels with confidence ≥ min_conf) from `camera_to_world`: RGB bytes,
  // size of `target`, whose index map then holds each pixel's surfel. Discs are capped at
  // max_footprint_px (scale it with a target larger than the camera's image).
  std::vector<std::uint8_t> render_view(const Eigen::Isometry3d& camera_to_world, RenderTarget& target,
                                        float min_conf, float max_footprint_px = 3.0f);

private:
  // Submits the recording, waits, and keeps its stage times: the SLAM stages' only submission point.
  void submit_and_collect();
  // The camera's motion from the last good frame to this one under the constant-velocity model.
  Eigen::Isometry3d predicted_motion(std::optional<double> timestamp) const;
  // The second attempt at a failed frame; the first ok result, else the first attempt's.
  TrackResult recover(const TrackResult& failed, const Eigen::Isometry3d& guess, std::size_t valid);

  gpu::Context& ctx_;
  SlamConfig config_;
  Preprocess preprocess_;
  Tracker tracker_;
  Tracker recovery_tracker_;
  SurfelMap map_;
  RenderTarget model_;
  std::optional<RenderTarget> label_target_;
  // The fused frame's level-0 maps moved to its pose's time (SlamConfig::deskew_fused_frame).
  std::optional<gpu::TypedBuffer<glm::vec4>> deskewed_vertices_, deskewed_normals_;
  std::optional<RenderedView> label_view_;
  gpu::CommandStream stream_;
  gpu::StageStatistics stats_;
  std::vector<gpu::StageTime> frame_times_;
  Eigen::Isometry3d last_good_;
  Eigen::Isometry3d model_pose_ = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> motion_guess_;  // set_motion_guess, for the next frame only
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();  // the last tracked motion ...
  double velocity_dt_ = 0;                                       // ... and its interval (0: unknown)
  std::optional<double> last_good_time_;
  Eigen::Isometry3d initial_;
  std::uint32_t frame_ = 0;
  std::uint32_t failures_ = 0;
  std::uint32_t recoveries_ = 0;
  std::uint32_t degenerate_frames_ = 0;
  std::vector<Eigen::Isometry3d> trajectory_;
};

}  // namespace semap::slam
