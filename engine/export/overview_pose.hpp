// A camera pose that shows the whole map: from the trajectory's centroid pulled back (against
// the mean viewing direction) and up (against the cameras' mean image-down axis), far enough for
// the map to fit the vertical field of view, looking at the map's centre (the per-axis median
// of the surfel positions). With back-face culling in the renderer, walls between that camera
// and the map's inside do not hide it.
#pragma once

#include <Eigen/Geometry>

#include <span>
#include <vector>

namespace semap::exporter {

struct OverviewCamera {
  float fy = 262.5f;    // vertical focal length in pixels
  int height = 240;     // image height in pixels
  float far_m = 10.0f;  // the renderer's far plane: the whole map stays in front of it
};

// poses: camera-to-world (image x right, y down, z forward); points: map positions (world).
Eigen::Isometry3d overview_pose(std::span<const Eigen::Isometry3d> poses, std::span<const Eigen::Vector3f> points,
                                const OverviewCamera& camera = {});

}  // namespace semap::exporter
