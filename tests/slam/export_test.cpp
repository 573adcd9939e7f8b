// Exports: TUM trajectories round-trip, association, ATE after alignment and RPE against
// trajectories whose errors are known by construction; the surfel PLY header and size.
#include "export/ply.hpp"
#include "export/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

namespace semap::exporter {
namespace {

Trajectory circle(std::size_t n, double dt0 = 0) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    StampedPose p;
    p.timestamp = i / 30.0 + dt0;
    p.pose.linear() = Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
    p.pose.translation() = Eigen::Vector3d(std::cos(0.05 * i), 0.3 * std::sin(0.07 * i), std::sin(0.05 * i));
    t.push_back(p);
  }
  return t;
}

TEST(Trajectory, RigidlyMovedCopyHasZeroAteAndRpe) {
  const auto gt = circle(200);
  Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
  g.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  g.translation() = Eigen::Vector3d(1, -2, 0.5);
  Trajectory est = circle(200, 0.004);  // stamps 4 ms off: still associated
  for (auto& p : est) p.pose = g * p.pose;
  const auto e = evaluate(gt, est);
  EXPECT_EQ(e.pairs, 200u);
  EXPECT_LT(e.ate_rmse_m, 1e-9);
  EXPECT_LT(e.rpe_trans_m, 1e-9);
  EXPECT_LT(e.rpe_rot_deg, 1e-6);
  EXPECT_TRUE(e.alignment.isApprox(g.inverse(), 1e-9));
}

TEST(Trajectory, KnownOffsetsGiveKnownErrors) {
  const auto gt = circle(100);
  Trajectory est = gt;
  // Alternating ±1 cm along a fixed axis: zero mean (alignment cannot remove it), RMSE 1 cm;
  // consecutive relative translations then differ by 2 cm.
  for (std::size_t i = 0; i < est.size(); ++i)
    est[i].pose.translation() += Eigen::Vector3d(0, 0.01 * (i % 2 ? 1 : -1), 0);
  const auto e = evaluate(gt, est);
  EXPECT_NEAR(e.ate_rmse_m, 0.01, 2e-4);
  EXPECT_NEAR(e.rpe_trans_m, 0.02, 1e-3);
}

TEST(Trajectory, AssociationIsOneToOneWithinTolerance) {
  Trajectory gt = circle(10), est = circle(10, 0.015);
  est.push_back(est.back());
  est.back().timestamp += 1.0;  // nothing near: left out
  const auto pairs = associate(gt, est, 0.02);
  ASSERT_EQ(pairs.size(), 10u);
  for (std::size_t i = 0; i < pairs.size(); ++i) EXPECT_EQ(pairs[i].first, pairs[i].second);
  EXPECT_TRUE(associate(gt, est, 0.01).empty());
}

TEST(Trajectory, WriteThenReadRoundTrips) {
  const auto t = circle(20);
  const auto file = std::filesystem::temp_directory_path() / "semap_traj_test.txt";
  write_tum_trajectory(file, t);
  const auto back = read_tum_trajectory(file);
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back[i].timestamp, t[i].timestamp, 1e-6);
    EXPECT_TRUE(back[i].pose.isApprox(t[i].pose, 1e-6));
  }
  std::filesystem::remove(file);
}

TEST(SurfelPly, HeaderAndBodySize) {
  std::vector<slam::Surfel> s(5);
  for (std::size_t i = 0; i < s.size(); ++i) s[i].pos_conf = glm::vec4(float(i), 0, 1, float(i) * 3.0f);
  const auto file = std::filesystem::temp_directory_path() / "semap_ply_test.ply";
  EXPECT_EQ(write_surfel_ply(file, s, 4.0f), 3u);  // confidences 6, 9, 12
  std::ifstream in(file, std::ios::binary);
  std::string line, header;
  while (std::getline(in, line) && line != "end_header") header += line + "\n";
  EXPECT_NE(header.find("element vertex 3"), std::string::npos);
  EXPECT_NE(header.find("property float radius"), std::string::npos);
  const auto body_start = in.tellg();
  in.seekg(0, std::ios::end);
  EXPECT_EQ(std::size_t(in.tellg() - body_start), 3u * (6 * 4 + 3 + 2 * 4));
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace semap::exporter
