#include "slam/tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>

namespace semap::slam {

Eigen::Isometry3d twist_exp(const Eigen::Matrix<double, 6, 1>& xi) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = xi.tail<3>();
  const double angle = w.norm();
  if (angle > 1e-12) t.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  t.translation() = xi.head<3>();
  return t;
}

Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& pose) {
  Eigen::Isometry3d t = pose;
  t.linear() = Eigen::Quaterniond(pose.linear()).normalized().toRotationMatrix();
  return t;
}

glm::mat4 to_glm(const Eigen::Isometry3d& pose) {
  glm::mat4 m(1.0f);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(pose.matrix()(r, c));
  return m;
}

Eigen::Isometry3d to_eigen(const glm::mat4& m) {
  Eigen::Matrix4d e;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) e(r, c) = m[c][r];
  Eigen::Isometry3d t;
  t.matrix() = e;
  return t;
}

Tracker::Tracker(gpu::Context& ctx, TrackerConfig config)
    : config_(config),
      reduce_(ctx, config.photometric_huber),
      sums_(ctx, kIcpRowFloats, "icp sums", gpu::MemoryUse::readback) {}

TrackResult Tracker::track(gpu::CommandStream& stream, const Preprocess& frame, const RenderTarget& model,
                           const Eigen::Isometry3d& model_pose, const Eigen::Isometry3d& guess,
                           std::size_t valid, const std::function<void(gpu::CommandStream&)>& on_submitted) {
  TrackResult result;
  // The unknown: frame camera -> model camera, refined by left increments in the model camera.
  Eigen::Isometry3d rel = model_pose.inverse() * guess;
  const IcpModel m{model.vertices, model.normals, model.gradient, model.size};
  IcpSystem last;
  bool first = true;
  const int levels = static_cast<int>(std::min<std::size_t>(frame.levels(), config_.iterations.size()));
  for (int level = levels - 1; level >= 0; --level) {
    const FrameLevel& fl = frame.level(level);
    const IcpFrame f{fl.vertices, fl.normals, fl.intensity, fl.size};
    for (int it = 0; it < config_.iterations[level]; ++it) {
      if (!first) stream.begin();
      first = false;
      shader::IcpParams p{to_glm(rel),
                          fl.intrinsics,
                          model.intrinsics,
                          fl.size.width,
                          fl.size.height,
                          model.size.width,
                          model.size.height,
                          config_.max_dist_m * float(1 << level),
                          config_.min_normal_cos,
                          config_.huber_m,
                          config_.rgb_weight};
      stream.begin_stage("tracking");
      reduce_.record(stream, f, m, p, sums_);
      stream.end_stage();
      stream.submit();
      stream.wait();
      if (on_submitted) on_submitted(stream);
      ++result.iterations;
      const auto sums = sums_.download();
      last = unpack_icp_system(sums);
      if (last.inliers < 6) break;
      const Eigen::Matrix<double, 6, 1> xi = last.H.ldlt().solve(-last.b);
      if (!xi.allFinite()) break;
      rel = twist_exp(xi) * rel;
      if (xi.norm() < config_.convergence) break;
    }
  }
  if (first) {  // no iterations configured: still run what was recorded
    stream.submit();
    stream.wait();
    if (on_submitted) on_submitted(stream);
  }
  // Re-orthonormalised: Isometry3d::inverse() transposes the rotation, so a rotation off by ε
  // comes back from P · (P⁻¹ · guess) off by about 3ε; chained over frames that grew from
  // rounding (1e-16) to centimetre pose errors in ~25 frames (benchmarks/RESULTS.md, SLAM).
  result.pose = orthonormalized(model_pose * rel);

  // Quality of the final iteration at the finest level (DESIGN.md: inliers, residual, condition, jump).
  result.inlier_ratio = valid ? last.inliers / double(valid) : 0.0;
  result.rms_m = last.inliers > 0 ? std::sqrt(last.error / last.inliers) : INFINITY;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(last.H, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(5);
  result.condition = lo > 0 ? hi / lo : INFINITY;
  const Eigen::Isometry3d jump = guess.inverse() * result.pose;
  const double jump_t = jump.translation().norm();
  const double jump_r = Eigen::AngleAxisd(jump.linear()).angle() * 180.0 / M_PI;
  if (!result.pose.matrix().allFinite()) result.failure = "non-finite pose";
  else if (result.inlier_ratio < config_.min_inlier_ratio) result.failure = "too few inliers";
  else if (result.rms_m > config_.max_rms_m) result.failure = "large residual";
  else if (!(result.condition < config_.max_condition)) result.failure = "ill-conditioned";
  else if (jump_t > config_.max_translation_m || jump_r > config_.max_rotation_deg) result.failure = "implausible jump";
  result.ok = result.failure.empty();
  return result;
}

}  // namespace semap::slam
