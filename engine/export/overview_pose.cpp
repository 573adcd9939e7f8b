#include "export/overview_pose.hpp"

#include <algorithm>
#include <cmath>

namespace semap::exporter {
namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Any unit vector perpendicular to `a`.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& a) {
  const Eigen::Vector3d b = std::abs(a.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return a.cross(b).normalized();
}

}  // namespace

Eigen::Isometry3d overview_pose(std::span<const Eigen::Isometry3d> poses, std::span<const Eigen::Vector3f> points,
                                const OverviewCamera& camera) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(), forward = Eigen::Vector3d::Zero(), up = Eigen::Vector3d::Zero();
  for (const auto& p : poses) {
    centroid += p.translation();
    forward += p.linear().col(2);
    up -= p.linear().col(1);  // image y points down
  }
  if (!poses.empty()) centroid /= double(poses.size());
  up = up.norm() > 1e-6 ? up.normalized() : Eigen::Vector3d(0, -1, 0);
  forward -= up * forward.dot(up);  // horizontal part
  forward = forward.norm() > 1e-6 ? forward.normalized() : perpendicular(up);

  // The map's centre and radius (robust: the median point and the 80th percentile distance).
  Eigen::Vector3d centre = centroid + 2.0 * forward;
  double radius = 1.0;
  if (!points.empty()) {
    std::vector<double> xs, ys, zs;
    xs.reserve(points.size()), ys.reserve(points.size()), zs.reserve(points.size());
    for (const auto& p : points) xs.push_back(p.x()), ys.push_back(p.y()), zs.push_back(p.z());
    centre = {median_of(std::move(xs)), median_of(std::move(ys)), median_of(std::move(zs))};
    std::vector<double> d;
    d.reserve(points.size());
    for (const auto& p : points) d.push_back((p.cast<double>() - centre).norm());
    const auto k = d.begin() + static_cast<std::ptrdiff_t>(d.size() * 8 / 10);
    std::nth_element(d.begin(), k, d.end());
    radius = std::max(0.25, *k);
  }

  // Pull back and up from the centroid (about 35° above the horizon), then set the distance so
  // that the map's radius fits the vertical field of view, in front of the far plane.
  const Eigen::Vector3d eye0 = centroid - forward * radius + up * 0.7 * radius;
  Eigen::Vector3d dir = eye0 - centre;
  dir = dir.norm() > 1e-6 ? dir.normalized() : (-forward + 0.7 * up).normalized();
  const double half_fov = std::atan(0.5 * camera.height / camera.fy);
  const double fit = 1.1 * radius / std::tan(half_fov);
  const double distance = std::clamp(fit, 0.5, std::max(0.5, double(camera.far_m) - 1.2 * radius));
  const Eigen::Vector3d eye = centre + dir * distance;

  // Look at the centre with the image's y axis along -up.
  const Eigen::Vector3d z = (centre - eye).normalized();
  Eigen::Vector3d x = (-up).cross(z);
  x = x.norm() > 1e-6 ? x.normalized() : perpendicular(z);
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

}  // namespace semap::exporter
