// Frame-to-model tracking (DESIGN.md "Tracking"; modelled on InfiniTAM v3's extended tracker):
// coarse-to-fine Gauss-Newton over the frame's pyramid against model maps rendered at a
// reference pose, point-to-plane ICP plus a weighted photometric term, Huber weights, the
// normal equations reduced on the GPU (slam/icp_reduce) and the 6×6 system solved with Eigen's
// LDLT on the host: one submission per iteration. Failure is detected and reported.
#pragma once

#include "gpu/command_stream.hpp"
#include "slam/icp_reduce.hpp"
#include "slam/preprocess.hpp"
#include "slam/surfel_map.hpp"

#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <string>

namespace semap::slam {

struct TrackerConfig {
  std::array<int, 3> iterations{10, 6, 4};  // per level, finest (0) first; levels beyond the pyramid are ignored
  float max_dist_m = 0.1f;                  // association distance at the finest level (doubled per coarser level)
  float min_normal_cos = 0.8f;              // association: normals within ~37°
  float huber_m = 0.02f;                    // Huber threshold of point-to-plane residuals
  float rgb_weight = 0.0f;                  // λ of the photometric term relative to ICP (0: geometry only)
  float photometric_huber = 0.1f;
  // Failure tests on the final (finest) iteration.
  float min_inlier_ratio = 0.1f;            // inliers / valid frame pixels
  float max_rms_m = 0.03f;                  // √(Σ w r² / inliers)
  double max_condition = 1e8;               // of the ICP system (eigenvalue ratio)
  float max_translation_m = 0.2f;           // jump from the initial guess
  float max_rotation_deg = 20.0f;
  double convergence = 1e-6;                // stop a level when |ξ| falls below this
};

struct TrackResult {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // camera-to-world estimate
  bool ok = false;
  std::string failure;  // why it was rejected, empty when ok
  double inlier_ratio = 0;
  double rms_m = 0;
  double condition = 0;
  int iterations = 0;
};

class Tracker {
public:
  Tracker(gpu::Context& ctx, TrackerConfig config = {});

  // `stream` is recording (e.g. the preprocessing of this frame); the tracker submits it with
  // the first iteration and records one submission per further iteration. After each submission
  // `on_submitted` receives the stream (for its timings). model: rendered at model_pose.
  // valid_pixels: pixels with valid depth at level 0 (the base of the inlier ratio).
  TrackResult track(gpu::CommandStream& stream, const Preprocess& frame, const RenderTarget& model,
                    const Eigen::Isometry3d& model_pose, const Eigen::Isometry3d& guess, std::size_t valid_pixels,
                    const std::function<void(gpu::CommandStream&)>& on_submitted = {});
  const TrackerConfig& config() const { return config_; }

private:
  TrackerConfig config_;
  IcpReduce reduce_;
  gpu::TypedBuffer<float> sums_;
};

// Left-multiplied increment exp(ξ) for ξ = (t, ω) (rotation by the axis-angle ω).
Eigen::Isometry3d twist_exp(const Eigen::Matrix<double, 6, 1>& xi);
// The nearest proper rigid motion (rotation through a normalised quaternion): chained poses
// must stay orthonormal, or Isometry3d::inverse() (a transpose) amplifies the error per frame.
Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& pose);
glm::mat4 to_glm(const Eigen::Isometry3d& pose);
Eigen::Isometry3d to_eigen(const glm::mat4& m);

}  // namespace semap::slam
