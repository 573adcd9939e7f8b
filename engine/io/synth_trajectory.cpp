#include "io/synth_trajectory.hpp"

#include "io/synth_random.hpp"

#include <algorithm>
#include <cmath>

namespace semap::io::synth {

Eigen::Isometry3d look_pose(glm::vec3 eye, float yaw_f, float pitch_f, float roll_f) {
  const double yaw = yaw_f, pitch = pitch_f, roll = roll_f;  // orthonormal to double precision
  const Eigen::Vector3d forward(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  const Eigen::Vector3d right0 = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down0 = forward.cross(right0);
  const Eigen::Vector3d right = std::cos(roll) * right0 + std::sin(roll) * down0;
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = down;
  pose.linear().col(2) = forward;
  pose.translation() = Eigen::Vector3d(eye.x, eye.y, eye.z);
  return pose;
}

Trajectory::Trajectory(const Room& room, std::uint64_t seed, Motion motion) {
  Rng r(hash(seed, 0x7a11));
  const glm::vec3 s = room.size;
  centre_ = {0.5f * s.x + r.uniform(-0.15f, 0.15f) * s.x * 0.3f, 0.5f * s.y + r.uniform(-0.15f, 0.15f) * s.y * 0.3f};
  // Keep about a metre from the walls so tall furniture (at most ~0.6 m deep) stays out of the way.
  radius_ = {std::max(0.3f, std::min(0.5f * s.x - 1.1f, 0.5f * s.x * r.uniform(0.3f, 0.5f))),
             std::max(0.3f, std::min(0.5f * s.y - 1.1f, 0.5f * s.y * r.uniform(0.3f, 0.5f)))};
  height_ = r.uniform(1.3f, 1.65f);
  const float speed = motion == Motion::fast ? r.uniform(0.9f, 1.3f) : r.uniform(0.3f, 0.45f);  // m/s along the loop
  angular_speed_ = speed / (0.5f * (radius_.x + radius_.y)) * (r.chance(0.5f) ? 1.0f : -1.0f);
  phase_ = r.uniform(0.0f, 6.2831853f);
  yaw_offset_ = r.uniform(-0.4f, 0.4f);
  pitch_ = r.uniform(-0.3f, -0.15f);
  const float fast = motion == Motion::fast ? 1.0f : 0.0f;
  auto waves = [&](std::vector<Wave>& out, int n, float amp, float f_lo, float f_hi) {
    for (int i = 0; i < n; ++i) out.push_back({amp * r.uniform(0.5f, 1.0f), r.uniform(f_lo, f_hi), r.uniform(0.0f, 6.2831853f)});
  };
  // Slow wandering plus the small fast shake of a hand-held camera (larger in the fast variant).
  waves(x_, 2, 0.15f, 0.1f, 0.4f), waves(x_, 2, 0.004f + 0.008f * fast, 6.0f, 15.0f);
  waves(y_, 2, 0.15f, 0.1f, 0.4f), waves(y_, 2, 0.004f + 0.008f * fast, 6.0f, 15.0f);
  waves(z_, 2, 0.08f, 0.1f, 0.5f), waves(z_, 1, 0.003f + 0.006f * fast, 6.0f, 15.0f);
  // Looking around: swings of the view direction away from "outwards".
  waves(yaw_, 2, 0.7f + 0.4f * fast, 0.15f + 0.4f * fast, 0.4f + 0.8f * fast), waves(yaw_, 1, 0.004f + 0.01f * fast, 5.0f, 12.0f);
  // A nod with a period under ten seconds (up to the ceiling, down to the floor), and a slower drift.
  pitch_waves_.push_back({r.uniform(0.42f, 0.5f), r.uniform(0.5f, 0.7f) + 0.4f * fast, r.uniform(0.0f, 6.2831853f)});
  waves(pitch_waves_, 1, 0.12f, 0.1f, 0.3f);
  waves(pitch_waves_, 1, 0.003f + 0.008f * fast, 5.0f, 12.0f);
  waves(roll_, 2, 0.04f, 0.2f, 0.6f), waves(roll_, 1, 0.002f + 0.006f * fast, 5.0f, 12.0f);
}

float Trajectory::sum(const std::vector<Wave>& waves, double t) {
  double v = 0.0;
  for (const Wave& w : waves) v += w.amplitude * std::sin(w.frequency * t + w.phase);
  return float(v);
}

Eigen::Isometry3d Trajectory::pose(double t) const {
  const float a = phase_ + angular_speed_ * float(t);
  const glm::vec3 eye(centre_.x + radius_.x * std::cos(a) + sum(x_, t), centre_.y + radius_.y * std::sin(a) + sum(y_, t),
                      height_ + sum(z_, t));
  // Across the room from the loop, swinging to either side; mostly tilted down at the room,
  // sometimes up towards the ceiling.
  const float yaw = a + 3.14159265f + yaw_offset_ + sum(yaw_, t);  // across the room, swinging to the sides
  const float pitch = std::clamp(pitch_ + sum(pitch_waves_, t), -1.2f, 0.6f);
  return look_pose(eye, yaw, pitch, sum(roll_, t));
}

Eigen::Isometry3d random_view(const Room& room, std::uint64_t seed) {
  Rng r(hash(seed, 0x51e3));
  const glm::vec3 s = room.size;
  glm::vec3 eye{0.5f * s.x, 0.5f * s.y, 1.5f};
  for (int attempt = 0; attempt < 100; ++attempt) {
    const glm::vec3 p{r.uniform(0.6f, s.x - 0.6f), r.uniform(0.6f, s.y - 0.6f), r.uniform(0.9f, 1.9f)};
    bool clear = true;
    for (const Obstacle& o : room.obstacles)
      if (p.x > o.lo.x - 0.3f && p.x < o.hi.x + 0.3f && p.y > o.lo.y - 0.3f && p.y < o.hi.y + 0.3f && p.z < o.hi.z + 0.35f)
        clear = false;
    if (clear) {
      eye = p;
      break;
    }
  }
  // Mostly aimed at furniture (as a person filming a room does), otherwise anywhere.
  float yaw = r.uniform(0.0f, 6.2831853f), pitch = r.uniform(-0.8f, 0.25f);
  if (!room.obstacles.empty() && r.chance(0.75f)) {
    const Obstacle& o = room.obstacles[std::size_t(r.integer(0, int(room.obstacles.size()) - 1))];
    const glm::vec3 target = 0.5f * (o.lo + o.hi) + glm::vec3(0.0f, 0.0f, 0.25f * (o.hi.z - o.lo.z));
    const glm::vec3 d = target - eye;
    if (glm::length(glm::vec2(d)) > 0.3f) {
      yaw = std::atan2(d.y, d.x) + r.uniform(-0.35f, 0.35f);
      pitch = std::clamp(std::atan2(d.z, glm::length(glm::vec2(d))) + r.uniform(-0.2f, 0.2f), -1.1f, 0.4f);
    }
  }
  return look_pose(eye, yaw, pitch, r.uniform(-0.08f, 0.08f));
}

}  // namespace semap::io::synth
