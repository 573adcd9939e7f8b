#include "synthetic_scene.hpp"

#include <cmath>
#include <limits>

namespace semap::test {
namespace {

// Room: x in [-2, 2], y in [-1.2, 1.3] (y down: floor at +1.3), z in [-1, 4].
constexpr double kRoomMin[3] = {-2.0, -1.2, -1.0};
constexpr double kRoomMax[3] = {2.0, 1.3, 4.0};
const Eigen::Vector3d kSphereCentre(0.6, 0.5, 2.6);
constexpr double kSphereRadius = 0.45;
const Eigen::Vector3d kBlockMin(-1.3, 0.3, 2.0), kBlockMax(-0.5, 1.3, 2.9);

double hit_room(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) continue;
    for (double wall : {kRoomMin[a], kRoomMax[a]}) {
      const double s = (wall - o[a]) / d[a];
      if (s > 1e-6 && s < t) t = s;
    }
  }
  return t;
}

double hit_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d oc = o - kSphereCentre;
  const double b = oc.dot(d), c = oc.squaredNorm() - kSphereRadius * kSphereRadius;
  const double disc = b * b - c * d.squaredNorm();
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = (-b - std::sqrt(disc)) / d.squaredNorm();
  return t > 1e-6 ? t : std::numeric_limits<double>::infinity();
}

double hit_block(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < kBlockMin[a] || o[a] > kBlockMax[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double s0 = (kBlockMin[a] - o[a]) / d[a], s1 = (kBlockMax[a] - o[a]) / d[a];
    if (s0 > s1) std::swap(s0, s1);
    t0 = std::max(t0, s0);
    t1 = std::min(t1, s1);
  }
  return (t0 <= t1 && t0 > 1e-6) ? t0 : std::numeric_limits<double>::infinity();
}

std::uint32_t pattern(const Eigen::Vector3d& p) {
  // Smooth stripes of different frequency per axis: texture for the photometric term.
  const double a = 0.5 + 0.5 * std::sin(7.0 * p.x() + 2.0 * std::sin(3.0 * p.z()));
  const double b = 0.5 + 0.5 * std::sin(5.0 * p.y() + 4.0 * p.z());
  const auto r = static_cast<std::uint32_t>(40 + 200 * a), g = static_cast<std::uint32_t>(40 + 200 * b),
             bl = static_cast<std::uint32_t>(40 + 100 * (a + b) / 2);
  return r | g << 8 | bl << 16 | 0xFF000000u;
}

}  // namespace

SyntheticFrame render_synthetic(std::uint32_t width, std::uint32_t height, glm::vec4 k,
                                const Eigen::Isometry3d& c2w) {
  return render_synthetic_rows(width, height, k, [&](double) { return c2w; });
}

SyntheticFrame render_synthetic_rows(std::uint32_t width, std::uint32_t height, glm::vec4 k,
                                     const std::function<Eigen::Isometry3d(double)>& row_pose) {
  SyntheticFrame f;
  f.depth.assign(std::size_t{width} * height, 0.0f);
  f.rgba.assign(f.depth.size(), 0u);
  for (std::uint32_t y = 0; y < height; ++y) {
    const Eigen::Isometry3d c2w = row_pose((y + 0.5) / height);
    const Eigen::Vector3d o = c2w.translation();
    for (std::uint32_t x = 0; x < width; ++x) {
      const Eigen::Vector3d ray_c((x - k.z) / k.x, (y - k.w) / k.y, 1.0);  // z = 1: t is the depth
      const Eigen::Vector3d d = c2w.linear() * ray_c;
      const double t = std::min({hit_room(o, d), hit_sphere(o, d), hit_block(o, d)});
      if (!std::isfinite(t)) continue;
      const std::size_t i = std::size_t{y} * width + x;
      f.depth[i] = static_cast<float>(t);
      f.rgba[i] = pattern(o + t * d);
    }
  }
  return f;
}

Eigen::Isometry3d synthetic_pose(double tx, double ty, double tz, double yaw_deg, double pitch_deg) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = (Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  p.translation() = Eigen::Vector3d(tx, ty, tz);
  return p;
}

}  // namespace semap::test
