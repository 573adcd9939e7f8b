#include "slam/tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semap::slam {

Eigen::Isometry3d twist_exp(const Eigen::Matrix<double, 6, 1>& xi) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = xi.tail<3>();
  const double angle = w.norm();
  if (angle > 1e-12) t.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
  t.translation() = xi.head<3>();
  return t;
}

Eigen::Matrix<double, 6, 1> twist_between(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  const Eigen::Isometry3d d = to * from.inverse();
  const Eigen::AngleAxisd aa(d.linear());
  Eigen::Matrix<double, 6, 1> xi;
  xi.head<3>() = d.translation();
  xi.tail<3>() = aa.angle() * aa.axis();
  return xi;
}

GaussNewtonStep solve_step(const Eigen::Matrix<double, 6, 6>& H_in, const Eigen::Matrix<double, 6, 1>& b_in,
                           const Eigen::Matrix<double, 6, 1>& deviation, double degenerate_ratio, double motion_prior,
                           double degenerate_info, double count,
                           const Eigen::Matrix<double, 6, 6>* prediction_covariance, double prediction_max) {
  GaussNewtonStep step;
  Eigen::Matrix<double, 6, 6> H = H_in;
  Eigen::Matrix<double, 6, 1> b = b_in;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> data(H, Eigen::EigenvaluesOnly);
  const double top = data.eigenvalues()(5);
  if (motion_prior > 0.0 && top > 0.0) {
    const double k = motion_prior * top;
    H.diagonal().array() += k;
    b += k * deviation;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(H);
  if (eig.info() != Eigen::Success) {
    step.xi.setConstant(NAN);
    return step;
  }
  const auto& l = eig.eigenvalues();  // ascending
  step.eigen_ratio = l(5) > 0 ? std::max(l(0), 0.0) / l(5) : 0.0;
  step.weakest = eig.eigenvectors().col(0);
  step.weakest_info = count > 0 ? l(0) / count : 0.0;
  const auto prediction_sd = [&](const auto& v) {
    return prediction_covariance ? std::sqrt(std::max(0.0, v.dot(*prediction_covariance * v))) : -1.0;
  };
  step.weakest_prediction_sd = prediction_sd(step.weakest);
  if (degenerate_ratio <= 0.0 && degenerate_info <= 0.0) {
    step.xi = H.ldlt().solve(-b);
    return step;
  }
  // The step within the span of the well-determined eigen-directions (a truncated eigen solve):
  // the estimate moves only where the data constrains it.
  if (!(l(5) > 0.0)) {
    step.xi.setConstant(NAN);
    return step;
  }
  for (int i = 0; i < 6; ++i) {
    const auto v = eig.eigenvectors().col(i);
    // A weak direction keeps the prediction unless the prediction's own record along it says
    // that the data, weak as it is, knows better.
    const bool weak = l(i) < degenerate_ratio * l(5) || l(i) < degenerate_info * count;
    const bool trusted = prediction_max <= 0.0 || (prediction_covariance && prediction_sd(v) < prediction_max);
    if (weak && trusted) {
      ++step.weak;
      continue;
    }
    step.xi -= v * (v.dot(b) / l(i));
  }
  return step;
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

shader::IcpMotion rolling_shutter_motion(const Eigen::Isometry3d& previous, const Eigen::Isometry3d& current, double dt,
                                         float readout_s, float reference) {
  shader::IcpMotion m{};
  m.omega.w = reference;
  if (!(dt > 0.0)) return m;
  // The body-frame motion over dt: previous⁻¹ · current maps the current camera into the
  // previous one; to first order its rotation vector and translation are the twist · dt.
  const Eigen::Isometry3d d = previous.inverse() * current;
  const Eigen::AngleAxisd aa(d.linear());
  const double s = readout_s / dt;
  const Eigen::Vector3d w = aa.angle() * aa.axis() * s, v = d.translation() * s;
  m.omega = glm::vec4(float(w.x()), float(w.y()), float(w.z()), reference);
  m.velocity = glm::vec4(float(v.x()), float(v.y()), float(v.z()), 0.0f);
  return m;
}

void Tracker::set_motion_reference(const Eigen::Isometry3d& previous_pose, double dt) {
  motion_from_ = previous_pose;
  motion_dt_ = dt;
}

Tracker::Tracker(gpu::Context& ctx, TrackerConfig config)
    : config_(config),
      reduce_(ctx, config.photometric_huber, config.conf_full, config.max_dist_ref_depth_m, 64, gpu::MapReads::automatic,
              config.rolling_shutter_readout_s != 0.0f),
      sums_(ctx, kIcpRowFloats, "icp sums", gpu::MemoryUse::readback) {
  icp_scale_.fill(config.huber_m);
  photometric_scale_.fill(config.photometric_huber);
}

void Tracker::observe_prediction_error(const Eigen::Matrix<double, 6, 1>& deviation) {
  if (!deviation.allFinite()) return;
  const double a = 1.0 / std::max(1, config_.prediction_window);
  prediction_moment_ = (1.0 - a) * prediction_moment_ + a * deviation * deviation.transpose();
  prediction_weight_ = (1.0 - a) * prediction_weight_ + a;
  prediction_cov_ = prediction_moment_ / prediction_weight_;
  ++predictions_observed_;
}

const Eigen::Matrix<double, 6, 6>* Tracker::prediction_covariance() const {
  return predictions_observed_ >= std::max(1, config_.prediction_min_frames) ? &prediction_cov_ : nullptr;
}

void Tracker::start(const Preprocess& frame, const RenderTarget& model, const Eigen::Isometry3d& model_pose,
                    const Eigen::Isometry3d& guess) {
  frame_ = &frame;
  model_ = &model;
  model_pose_ = model_pose;
  guess_ = guess;
  // The unknown: frame camera -> model camera, refined by left increments in the model camera.
  rel_ = model_pose.inverse() * guess;
  rel_guess_ = rel_;
  last_ = {};
  eigen_ratio_ = 0;
  weakest_.setZero();
  weak_ = weak_max_ = 0;
  weakest_prediction_sd_ = -1;
  level_ = static_cast<int>(std::min<std::size_t>(frame.levels(), config_.iterations.size())) - 1;
  iteration_ = 0;
  iterations_ = 0;
  level_done_ = false;
}

bool Tracker::record_iteration(gpu::CommandStream& s) {
  if (!frame_) throw std::logic_error("Tracker::record_iteration without start()");
  // Coarse to fine: a level ends after its iterations, on too few inliers or on convergence.
  while (level_ >= 0 &&
         (level_done_ || iteration_ >= config_.rotation_iterations[level_] + config_.iterations[level_])) {
    --level_;
    iteration_ = 0;
    level_done_ = false;
  }
  if (level_ < 0) return false;
  const FrameLevel& fl = frame_->level(level_);
  const IcpFrame f{fl.vertices, fl.normals, fl.intensity, fl.size};
  const IcpModel m{model_->vertices, model_->normals, model_->gradient, model_->colors, model_->size};
  const float fixed_gate = config_.max_dist_m * std::pow(config_.max_dist_growth, float(level_));
  const bool adaptive_icp = config_.icp_t_nu > 0.0f, adaptive_photometric = config_.photometric_t_nu > 0.0f;
  // The level's own residuals set the gate only once this frame has measured them (its second iteration).
  gate_m_ = adaptive_icp && config_.gate_sigmas > 0.0f && iteration_ > 0
                ? std::clamp(config_.gate_sigmas * icp_scale_[level_], std::min(config_.min_gate_m, fixed_gate),
                             fixed_gate)
                : fixed_gate;
  const shader::IcpParams p{.frame_to_model = to_glm(rel_),
                            .robust = {adaptive_icp ? config_.icp_t_nu : 0.0f,
                                       adaptive_photometric ? photometric_scale_[level_] : config_.photometric_huber,
                                       adaptive_photometric ? config_.photometric_t_nu : 0.0f, 0.0f},
                            .model_intrinsics = model_->intrinsics,
                            .width = fl.size.width,
                            .height = fl.size.height,
                            .model_width = model_->size.width,
                            .model_height = model_->size.height,
                            .max_dist = gate_m_,
                            .min_normal_cos = config_.min_normal_cos,
                            .huber = adaptive_icp ? icp_scale_[level_] : config_.huber_m,
                            .rgb_weight = level_ < config_.photometric_levels ? config_.rgb_weight : 0.0f};
  rotation_phase_ = iteration_ < config_.rotation_iterations[level_];
  s.begin_stage("tracking");
  const shader::IcpMotion motion =
      config_.rolling_shutter_readout_s != 0.0f
          ? rolling_shutter_motion(motion_from_,
                                   config_.rolling_shutter_velocity_from_guess ? guess_ : model_pose_ * rel_, motion_dt_,
                                   config_.rolling_shutter_readout_s,
                                   config_.rolling_shutter_reference)
          : shader::IcpMotion{};
  reduce_.record(s, f, m, p, sums_, 0, motion);
  s.end_stage();
  return true;
}

void Tracker::update() {
  ++iterations_;
  ++iteration_;
  last_ = unpack_icp_system(sums_.download());
  // The scales' fixed-point step: σ² = (ν+1)/ν · Σ w r² / n with this iteration's weights.
  const auto rescale = [](float& scale, float nu, double wr2, double n, float lo, float hi) {
    if (nu <= 0.0f || n < 6) return;
    const double s = std::sqrt((nu + 1.0) / nu * wr2 / n);
    if (std::isfinite(s)) scale = float(std::clamp(s, double(lo), double(hi)));
  };
  rescale(icp_scale_[level_], config_.icp_t_nu, last_.error, last_.inliers, config_.icp_scale_min_m,
          config_.icp_scale_max_m);
  if (level_ < config_.photometric_levels && config_.rgb_weight > 0.0f)
    rescale(photometric_scale_[level_], config_.photometric_t_nu, last_.photometric_error, last_.photometric_count,
            config_.photometric_scale_min, config_.photometric_scale_max);
  if (last_.inliers < 6) {
    level_done_ = true;
    return;
  }
  const bool rotation_only = rotation_phase_;
  Eigen::Matrix<double, 6, 1> xi = Eigen::Matrix<double, 6, 1>::Zero();
  if (rotation_only) xi.tail<3>() = last_.H.bottomRightCorner<3, 3>().ldlt().solve(-last_.b.tail<3>());
  else {
    const GaussNewtonStep step = solve_step(last_.H, last_.b, twist_between(rel_guess_, rel_), config_.degenerate_ratio,
                                            config_.motion_prior, config_.degenerate_info, last_.inliers,
                                            prediction_covariance(), config_.degenerate_prediction_m);
    xi = step.xi;
    eigen_ratio_ = step.eigen_ratio;
    weakest_info_ = step.weakest_info;
    weakest_ = step.weakest;
    weakest_prediction_sd_ = step.weakest_prediction_sd;
    weak_ = step.weak;
    weak_max_ = std::max(weak_max_, step.weak);
  }
  if (!xi.allFinite()) {
    level_done_ = true;
    return;
  }
  rel_ = twist_exp(xi) * rel_;
  // Convergence ends the level's full iterations; a converged rotation phase goes on to them.
  if (xi.norm() < config_.convergence) {
    if (rotation_only) iteration_ = config_.rotation_iterations[level_];
    else level_done_ = true;
  }
}

TrackResult Tracker::result(std::size_t valid) const {
  TrackResult result;
  result.iterations = iterations_;
  result.icp_scale_m = config_.icp_t_nu > 0.0f ? icp_scale_[0] : config_.huber_m;
  result.photometric_scale = config_.photometric_t_nu > 0.0f ? photometric_scale_[0] : config_.photometric_huber;
  result.gate_m = gate_m_;
  result.eigen_ratio = eigen_ratio_;
  result.weakest_info = weakest_info_;
  result.weakest = weakest_;
  result.weak_directions = weak_;
  result.weak_max = weak_max_;
  result.weakest_prediction_sd = weakest_prediction_sd_;
  // Re-orthonormalised: Isometry3d::inverse() transposes the rotation, so a rotation off by ε
  // comes back from P · (P⁻¹ · guess) off by about 3ε; chained over frames that grew from
  // rounding (1e-16) to centimetre pose errors in ~25 frames (benchmarks/RESULTS.md, SLAM).
  result.pose = orthonormalized(model_pose_ * rel_);

  // Quality of the final iteration at the finest level (DESIGN.md: inliers, residual, condition, jump).
  result.inlier_ratio = valid ? last_.inliers / double(valid) : 0.0;
  result.rms_m = last_.inliers > 0 ? std::sqrt(last_.error / last_.inliers) : INFINITY;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(last_.H, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(5);
  result.condition = lo > 0 ? hi / lo : INFINITY;
  const Eigen::Isometry3d jump = guess_.inverse() * result.pose;
  const double jump_t = jump.translation().norm();
  const double jump_r = Eigen::AngleAxisd(jump.linear()).angle() * 180.0 / M_PI;
  if (!result.pose.matrix().allFinite()) result.failure = "non-finite pose";
  else if (result.inlier_ratio < config_.min_inlier_ratio) result.failure = "too few inliers";
  else if (result.rms_m > config_.max_rms_m) result.failure = "large residual";
  // The degeneracy-aware solve does not step along the directions that make the system
  // ill-conditioned (it keeps the prediction there): it fails a frame only when no direction is
  // left to solve; the condition test applies to the plain solve.
  else if (config_.degenerate_ratio > 0.0 || config_.degenerate_info > 0.0 ? weak_ >= 6
                                                                             : !(result.condition < config_.max_condition))
    result.failure = "ill-conditioned";
  else if (jump_t > config_.max_translation_m || jump_r > config_.max_rotation_deg) result.failure = "implausible jump";
  result.ok = result.failure.empty();
  return result;
}

TrackResult track_frame(Tracker& tracker, gpu::CommandStream& s, const Preprocess& frame, const RenderTarget& model,
                        const Eigen::Isometry3d& model_pose, const Eigen::Isometry3d& guess, std::size_t valid_pixels,
                        std::vector<gpu::StageTime>* times) {
  tracker.start(frame, model, model_pose, guess);
  while (tracker.record_iteration(s)) {
    s.submit();
    s.wait();
    if (times) times->insert(times->end(), s.timings().begin(), s.timings().end());
    tracker.update();
    s.begin();
  }
  return tracker.result(valid_pixels);
}

}  // namespace semap::slam
