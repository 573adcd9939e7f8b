// The dense SLAM loop of one sequence: preprocess, track against the map rendered at the last
// good pose (constant-velocity guess), fuse when tracking succeeded, render the model for the
// next frame. Failed frames keep the last good pose, are not fused and are counted; tracking
// resumes from the last good pose, so it recovers once the camera sees mapped space again.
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

struct SlamConfig {
  PreprocessConfig preprocess{};
  TrackerConfig tracker{};
  SurfelMapConfig map{};
  bool constant_velocity = true;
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
  std::size_t warmup_frames = 5;     // left out of the stage medians
};

struct FrameResult {
  std::uint32_t frame = 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // camera-to-world (last good pose on failure)
  bool tracked = false;  // the first frame counts as tracked (it defines the map)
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
  FrameResult process(std::span<const float> depth_m, std::span<const std::uint32_t> rgba,
                      const std::optional<Eigen::Isometry3d>& known_pose = std::nullopt);

  std::uint32_t frames() const { return frame_; }
  std::uint32_t failures() const { return failures_; }
  const std::vector<Eigen::Isometry3d>& trajectory() const { return trajectory_; }
  const gpu::StageStatistics& stage_statistics() const { return stats_; }
  SurfelMap& map() { return map_; }
  const RenderTarget& model() const { return model_; }  // rendered at the last fused pose
  const Preprocess& preprocess() const { return preprocess_; }  // the last frame's maps (level 0: full size)
  const SlamConfig& config() const { return config_; }
  gpu::Context& context() { return ctx_; }

  // A picture of the map (stable surfels) from `camera_to_world`: RGB bytes, size of `target`.
  std::vector<std::uint8_t> render_view(const Eigen::Isometry3d& camera_to_world, RenderTarget& target,
                                        float min_conf);

private:
  // Submits the recording, waits, and keeps its stage times: the SLAM stages' only submission point.
  void submit_and_collect();

  gpu::Context& ctx_;
  SlamConfig config_;
  Preprocess preprocess_;
  Tracker tracker_;
  SurfelMap map_;
  RenderTarget model_;
  gpu::CommandStream stream_;
  gpu::StageStatistics stats_;
  std::vector<gpu::StageTime> frame_times_;
  Eigen::Isometry3d last_good_;
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d initial_;
  std::uint32_t frame_ = 0;
  std::uint32_t failures_ = 0;
  std::vector<Eigen::Isometry3d> trajectory_;
};

}  // namespace semap::slam
