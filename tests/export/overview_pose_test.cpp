// The overview camera sits behind and above the trajectory, looks at the map's centre, keeps the
// map in front of its far plane and has an upright image.
#include "export/overview_pose.hpp"

#include <gtest/gtest.h>

#include <random>

namespace semap::exporter {
namespace {

// World z up; cameras at 1.5 m looking along +x (image y = -z, image x = -y).
Eigen::Isometry3d camera_at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = Eigen::Vector3d(0, -1, 0);
  pose.linear().col(1) = Eigen::Vector3d(0, 0, -1);
  pose.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  pose.translation() = p;
  return pose;
}

TEST(OverviewPose, BehindAndAboveLookingAtTheMapCentre) {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 20; ++i) poses.push_back(camera_at({0.02 * i, 0.01 * i, 1.5}));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  std::vector<Eigen::Vector3f> points;
  const Eigen::Vector3f centre(3.0f, 0.2f, 1.0f);
  for (int i = 0; i < 5000; ++i) points.push_back(centre + Eigen::Vector3f(u(rng), u(rng), 0.6f * u(rng)));
  const OverviewCamera camera{262.5f, 240, 10.0f};
  const Eigen::Isometry3d pose = overview_pose(poses, points, camera);

  EXPECT_TRUE((pose.linear().transpose() * pose.linear()).isIdentity(1e-9));
  EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-9);
  const Eigen::Vector3d eye = pose.translation();
  EXPECT_GT(eye.z(), 1.5 + 0.5);  // above the cameras
  EXPECT_LT(eye.x(), 0.0);        // behind them (they look along +x)
  // The map's centre is straight ahead, and the image's up is the world's up.
  const Eigen::Vector3d c = pose.inverse() * centre.cast<double>();
  EXPECT_GT(c.z(), 0.0);
  EXPECT_NEAR(c.x() / c.z(), 0.0, 0.05);
  EXPECT_NEAR(c.y() / c.z(), 0.0, 0.05);
  EXPECT_LT(pose.linear().col(1).z(), -0.3);  // image y points downwards in the world
  EXPECT_NEAR(pose.linear().col(0).z(), 0.0, 1e-9);  // no roll
  for (const auto& p : points) EXPECT_LT((p.cast<double>() - eye).norm(), camera.far_m);
  // Most of the map is inside the picture.
  int inside = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d q = pose.inverse() * p.cast<double>();
    const double x = 262.5 * q.x() / q.z() + 159.5, y = 262.5 * q.y() / q.z() + 119.5;
    inside += q.z() > 0 && x >= 0 && x < 320 && y >= 0 && y < 240;
  }
  EXPECT_GT(inside, 4500);
}

TEST(OverviewPose, WithoutPointsOrPosesStillAPose) {
  const Eigen::Isometry3d a = overview_pose({}, {});
  EXPECT_TRUE(a.matrix().allFinite());
  EXPECT_NEAR(a.linear().determinant(), 1.0, 1e-9);
  const std::vector<Eigen::Isometry3d> one{camera_at({1, 2, 1.5})};
  const Eigen::Isometry3d b = overview_pose(one, {});
  EXPECT_TRUE(b.matrix().allFinite());
  EXPECT_GT(b.translation().z(), 1.5);
}

}  // namespace
}  // namespace semap::exporter
