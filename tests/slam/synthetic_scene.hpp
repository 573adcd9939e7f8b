// Analytic RGB-D frames for the SLAM tests: a box-shaped room with a sphere and a block inside,
// ray cast at any camera pose (exact depth, a procedural colour pattern on every surface), so a
// test knows the true geometry and motion independently of the code under test.
#pragma once

#include <Eigen/Geometry>
#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace semap::test {

struct SyntheticFrame {
  std::vector<float> depth;          // metres, 0 where nothing is hit
  std::vector<std::uint32_t> rgba;   // RGBA8, r in the low byte
};

// Pinhole camera (fx, fy, cx, cy) at camera_to_world (x right, y down, z forward).
SyntheticFrame render_synthetic(std::uint32_t width, std::uint32_t height, glm::vec4 intrinsics,
                                const Eigen::Isometry3d& camera_to_world);

// A rolling-shutter camera: row y ray cast from row_pose((y + 0.5) / height), the camera's pose
// when that row was read.
SyntheticFrame render_synthetic_rows(std::uint32_t width, std::uint32_t height, glm::vec4 intrinsics,
                                     const std::function<Eigen::Isometry3d(double)>& row_pose);

// A pose inside the room looking at its far wall, moved by (tx, ty, tz) and yaw/pitch in degrees.
Eigen::Isometry3d synthetic_pose(double tx, double ty, double tz, double yaw_deg, double pitch_deg);

}  // namespace semap::test
