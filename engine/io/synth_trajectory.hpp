// Camera paths through a synthetic room: a smooth handheld-like loop at human height that looks
// around the room (walls, furniture, now and then the floor and the ceiling), and a fast-motion
// variant. Poses are closed-form functions of time, so ground truth is exact at any instant.
#pragma once

#include "io/synth_scene.hpp"

#include <Eigen/Geometry>

#include <cstdint>

namespace semap::io::synth {

enum class Motion { handheld, fast };

// Camera-to-world from an eye position and viewing angles (z-up world; yaw about z from +x,
// pitch up from the horizontal, roll about the viewing axis). Camera: x right, y down, z forward.
Eigen::Isometry3d look_pose(glm::vec3 eye, float yaw, float pitch, float roll);

class Trajectory {
public:
  Trajectory(const Room& room, std::uint64_t seed, Motion motion);
  Eigen::Isometry3d pose(double t) const;

private:
  struct Wave {
    float amplitude, frequency, phase;  // frequency in rad/s
  };
  static float sum(const std::vector<Wave>& waves, double t);

  glm::vec2 centre_{0.0f}, radius_{1.0f};
  float height_ = 1.5f, angular_speed_ = 0.2f, phase_ = 0.0f, yaw_offset_ = 0.0f, pitch_ = -0.3f;
  std::vector<Wave> x_, y_, z_, yaw_, pitch_waves_, roll_;
};

// A random viewpoint for training images: inside the room, clear of furniture, at 0.9-1.9 m,
// looking anywhere around with a moderate downward tilt.
Eigen::Isometry3d random_view(const Room& room, std::uint64_t seed);

}  // namespace semap::io::synth
