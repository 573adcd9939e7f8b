#include "slam/dense_slam.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace semap::shader {
#include "common/tracking.glsl"
}

namespace semap::slam {
namespace {

// Level-0 points and normals moved to the pose's time (common/tracking.glsl rolling_shutter_point).
void deskew(std::vector<glm::vec4>& v, std::vector<glm::vec4>& n, ImageSize size, const shader::IcpMotion& m) {
  const glm::vec3 w(m.omega), vel(m.velocity);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const float d = shader::rolling_shutter_offset(std::uint32_t(i / size.width), size.height, m.omega.w);
    if (v[i].w != 0.0f) v[i] = glm::vec4(shader::rolling_shutter_point(glm::vec3(v[i]), d, w, vel), v[i].w);
    if (n[i].w != 0.0f) n[i] = glm::vec4(shader::rolling_shutter_normal(glm::vec3(n[i]), d, w), n[i].w);
  }
}

// The motion m continued for s times its duration (rotation angle and translation scaled).
Eigen::Isometry3d scaled_motion(const Eigen::Isometry3d& m, double s) {
  const Eigen::AngleAxisd aa(m.linear());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(aa.angle() * s, aa.axis()).toRotationMatrix();
  out.translation() = m.translation() * s;
  return out;
}

}  // namespace

TrackerConfig recovery_tracker() {
  TrackerConfig c;
  c.iterations = {10, 10, 12};
  c.rotation_iterations = {0, 0, 8};
  c.max_dist_m = 0.15f;
  return c;
}

SlamConfig effective_config(SlamConfig config) {
  // The rolling shutter is the sensor's, so the recovery tracker corrects it too.
  config.recovery.rolling_shutter_readout_s = config.tracker.rolling_shutter_readout_s;
  config.recovery.rolling_shutter_reference = config.tracker.rolling_shutter_reference;
  config.recovery.rolling_shutter_velocity_from_guess = config.tracker.rolling_shutter_velocity_from_guess;
  if (!config.depth_registered) config.tracker.rgb_weight = config.recovery.rgb_weight = 0.0f;
  // The degeneracy-aware solve holds a direction that neither term constrains; with geometry
  // alone a weak direction is not known to be free (TrackerConfig::degenerate_info).
  for (TrackerConfig* t : {&config.tracker, &config.recovery})
    if (t->rgb_weight <= 0.0f && !config.degenerate_without_photometric) t->degenerate_ratio = t->degenerate_info = 0.0;
  return config;
}

DenseSlam::DenseSlam(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, SlamConfig config,
                     const Eigen::Isometry3d& initial_pose)
    : ctx_(ctx),
      config_(effective_config(config)),
      preprocess_(ctx, size, intrinsics, config.preprocess),
      tracker_(ctx, config_.tracker),
      recovery_tracker_(ctx, config_.recovery),
      map_(ctx, size, intrinsics, config.map),
      model_(ctx, size, intrinsics),
      stream_(ctx),
      stats_(config.warmup_frames),
      last_good_(initial_pose),
      initial_(initial_pose) {
  const auto& range = config.preprocess.range;
  if (!(config.map.near_m <= range.min_m && config.map.far_m >= range.max_m))
    throw std::invalid_argument("slam: the map's render range [" + std::to_string(config.map.near_m) + ", " +
                                std::to_string(config.map.far_m) + "] m must contain the valid depth range [" +
                                std::to_string(range.min_m) + ", " + std::to_string(range.max_m) + "] m");
  if (config.label_view_footprint_px >= 0.0f) label_target_.emplace(ctx, size, intrinsics);
  if (config_.deskew_fused_frame && config_.tracker.rolling_shutter_readout_s != 0.0f) {
    deskewed_vertices_.emplace(ctx, size.pixels(), "deskewed vertices");
    deskewed_normals_.emplace(ctx, size.pixels(), "deskewed normals");
  }
}

void DenseSlam::submit_and_collect() {
  stream_.submit();
  stream_.wait();
  frame_times_.insert(frame_times_.end(), stream_.timings().begin(), stream_.timings().end());
}

Eigen::Isometry3d DenseSlam::predicted_motion(std::optional<double> timestamp) const {
  if (!config_.constant_velocity) return Eigen::Isometry3d::Identity();
  if (!config_.time_scaled_velocity || !timestamp || !last_good_time_ || velocity_dt_ <= 0) return velocity_;
  // A dropped frame doubles the interval; a stamp out of order or far off is not extrapolated.
  const double s = (*timestamp - *last_good_time_) / velocity_dt_;
  return s > 0 && s < 4 ? scaled_motion(velocity_, s) : velocity_;
}

TrackResult DenseSlam::recover(const TrackResult& failed, const Eigen::Isometry3d& guess, std::size_t valid) {
  std::vector<Eigen::Isometry3d> starts{last_good_};
  if (!guess.isApprox(last_good_, 1e-12)) starts.push_back(guess);
  for (const auto& start : starts) {
    TrackResult retry = track_frame(recovery_tracker_, stream_, preprocess_, model_, model_pose_, start, valid, &frame_times_);
    if (retry.ok) return retry;
  }
  return failed;
}

FrameResult DenseSlam::process(std::span<const float> depth_m, std::span<const std::uint32_t> rgba,
                               const std::optional<Eigen::Isometry3d>& known_pose, std::optional<double> timestamp) {
  FrameResult r;
  r.frame = frame_;
  frame_times_.clear();
  preprocess_.upload(depth_m, rgba);
  const std::size_t valid = pixels_in_range(depth_m, config_.preprocess.range);

  // The SLAM stages record; submissions are made here and in track_frame (the preprocessing goes
  // with the first tracking iteration, one submission per Gauss-Newton iteration), then fusion and
  // the model maps for the next frame go in one more.
  stream_.begin();
  stream_.begin_stage("preprocess");
  preprocess_.record(stream_);
  stream_.end_stage();
  double dt = 0;
  if (frame_ == 0) {
    r.pose = known_pose.value_or(initial_);
    r.tracked = true;
  } else {
    const Eigen::Isometry3d guess = last_good_ * (motion_guess_ ? *motion_guess_ : predicted_motion(timestamp));
    // The rolling-shutter correction's velocity: from the last good pose to the estimate, over
    // the stamps' interval (unstamped frames: SlamConfig::frame_interval_s).
    dt = timestamp && last_good_time_ ? *timestamp - *last_good_time_ : config_.frame_interval_s;
    // The second frame is tracked against the first as recorded (its skew unknown: no velocity
    // yet), so without the correction; from the third on, against frames fused at their pose's
    // time where SlamConfig::deskew_fused_frame.
    const double tracking_dt = frame_ == 1 && config_.deskew_fused_frame ? 0.0 : dt;
    tracker_.set_motion_reference(last_good_, tracking_dt);
    recovery_tracker_.set_motion_reference(last_good_, tracking_dt);
    r.tracking = track_frame(tracker_, stream_, preprocess_, model_, model_pose_, guess, valid, &frame_times_);
    if (!r.tracking.ok && config_.recover) {
      r.tracking = recover(r.tracking, guess, valid);
      r.recovered = r.tracking.ok;
      recoveries_ += r.recovered;
    }
    r.tracked = r.tracking.ok;
    degenerate_frames_ += r.tracked && r.tracking.weak_max > 0;
    if (r.tracked) {
      velocity_ = last_good_.inverse() * r.tracking.pose;
      r.pose = r.tracking.pose;
    } else {
      ++failures_;
      velocity_ = Eigen::Isometry3d::Identity();
      r.pose = last_good_;
    }
    if (known_pose) {
      r.tracked = true;
      velocity_ = last_good_.inverse() * *known_pose;
      r.pose = *known_pose;
    }
    // The interval the velocity spans (from the last good frame), when the frames are stamped.
    velocity_dt_ = r.tracked && timestamp && last_good_time_ ? *timestamp - *last_good_time_ : 0.0;
    // How far the estimate moved from the prediction, in the model camera as the tracker solves
    // (TrackerConfig::degenerate_prediction_m). Frames whose solve kept the prediction along some
    // direction say nothing about it there and are left out of the record.
    if (r.tracked && r.tracking.weak_max == 0) {
      const Eigen::Isometry3d to_model = model_pose_.inverse();
      const auto deviation = twist_between(to_model * guess, to_model * r.pose);
      tracker_.observe_prediction_error(deviation);
      recovery_tracker_.observe_prediction_error(deviation);
    }
  }
  // Where the next frame's tracking model is drawn (velocity_ is this frame's motion by now,
  // identity on the first frame).
  const bool predicted = config_.render_at_prediction && config_.constant_velocity;
  const Eigen::Isometry3d model_pose = predicted ? orthonormalized(r.pose * velocity_) : r.pose;
  if (r.tracked) {
    const glm::mat4 c2w = to_glm(r.pose);
    stream_.begin_stage("fusion");
    if (config_.map.cleanup_interval > 0 && frame_ > 0 && frame_ % config_.map.cleanup_interval == 0)
      map_.record_cleanup(stream_, frame_);
    const auto& l0 = preprocess_.level(0);
    if (deskewed_vertices_ && frame_ > 0) {
      // The maps were computed in the tracking submissions, which have completed.
      auto v = l0.vertices.download(), n = l0.normals.download();
      deskew(v, n, l0.size,
             rolling_shutter_motion(last_good_, r.pose, dt, config_.tracker.rolling_shutter_readout_s,
                                    config_.tracker.rolling_shutter_reference));
      deskewed_vertices_->upload(v);
      deskewed_normals_->upload(n);
      map_.record_fuse(stream_, *deskewed_vertices_, *deskewed_normals_, preprocess_.color(), c2w, frame_);
    } else {
      map_.record_fuse(stream_, l0.vertices, l0.normals, preprocess_.color(), c2w, frame_);
    }
    stream_.end_stage();
    stream_.begin_stage("rendering");
    const float min_conf = frame_ < config_.bootstrap_frames ? 0.0f : config_.track_min_conf;
    const SecondView label{.target = label_target_ ? &*label_target_ : nullptr,
                           .min_conf = config_.label_view_min_conf,
                           .max_footprint_px = config_.label_view_footprint_px};
    const bool label_with_model = label_target_ && !predicted;
    const auto rendered = map_.record_render(stream_, model_, glm::inverse(to_glm(model_pose)), min_conf,
                                             config_.render_footprint_px, config_.model_blend_rel,
                                             label_with_model ? &label : nullptr);
    if (label_with_model) label_view_ = rendered.second;
    else if (label_target_)
      label_view_ = map_.record_render(stream_, *label_target_, glm::inverse(c2w), config_.label_view_min_conf,
                                       config_.label_view_footprint_px)
                        .target;
    stream_.end_stage();
  }
  // Also when the frame failed: the preprocessing must run when no iteration took it along.
  submit_and_collect();
  if (r.tracked) {
    map_.sync();
    last_good_ = r.pose;
    model_pose_ = model_pose;
    last_good_time_ = timestamp;
    r.fused = true;
  }
  motion_guess_.reset();
  stats_.add_frame(frame_times_);
  trajectory_.push_back(r.pose);
  ++frame_;
  return r;
}

std::vector<std::uint8_t> DenseSlam::render_view(const Eigen::Isometry3d& camera_to_world, RenderTarget& target,
                                                 float min_conf, float max_footprint_px) {
  stream_.begin();
  map_.record_render(stream_, target, glm::inverse(to_glm(camera_to_world)), min_conf, max_footprint_px);
  stream_.submit();
  stream_.wait();
  const auto colors = target.colors.download();
  std::vector<std::uint8_t> rgb(colors.size() * 3, 0);
  for (std::size_t i = 0; i < colors.size(); ++i)
    for (int c = 0; c < 3; ++c)
      rgb[3 * i + c] = static_cast<std::uint8_t>(std::clamp(colors[i][c], 0.0f, 1.0f) * 255.0f + 0.5f);
  return rgb;
}

}  // namespace semap::slam
