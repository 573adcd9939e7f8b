#include "depth_agreement.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace semap::bench {

PairAgreement pair_agreement(const BenchFrame& a, const Eigen::Isometry3d& a_to_world, const BenchFrame& b,
                             const Eigen::Isometry3d& b_to_world, glm::vec4 k, ImageSize size) {
  const Eigen::Isometry3d b_to_a = a_to_world.inverse() * b_to_world;
  const int w = int(size.width), h = int(size.height);
  std::vector<double> near;
  PairAgreement out;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float z = b.depth[std::size_t(y) * w + x];
      if (!(z > 0.0f)) continue;
      const Eigen::Vector3d q = b_to_a * Eigen::Vector3d((x - k.z) * z / k.x, (y - k.w) * z / k.y, z);
      if (q.z() <= 0.1) continue;
      const long u = std::lround(k.x * q.x() / q.z() + k.z), v = std::lround(k.y * q.y() / q.z() + k.w);
      if (u < 0 || v < 0 || u >= w || v >= h) continue;
      const float za = a.depth[std::size_t(v) * w + std::size_t(u)];
      if (!(za > 0.0f)) continue;
      const double dz = std::abs(za - q.z());
      ++out.overlapping;
      out.within_2cm += dz < 0.02;
      if (dz < 0.1) near.push_back(dz);
    }
  if (!near.empty()) {
    std::nth_element(near.begin(), near.begin() + near.size() / 2, near.end());
    out.median_dz_m = near[near.size() / 2];
  }
  return out;
}

DepthAgreement depth_agreement(const Sequence& seq, const exporter::Trajectory& camera_to_world, std::size_t gap,
                               std::size_t stride) {
  std::map<double, Eigen::Isometry3d> poses;
  for (const auto& p : camera_to_world) poses.emplace(p.timestamp, p.pose);
  const auto pose_of = [&](double t) -> std::optional<Eigen::Isometry3d> {
    const auto it = poses.lower_bound(t - 1e-6);
    if (it == poses.end() || std::abs(it->first - t) > 1e-6) return std::nullopt;
    return it->second;
  };
  DepthAgreement out;
  std::vector<double> medians;
  double share_sum = 0;
  for (std::size_t b = gap; b < seq.size(); b += std::max<std::size_t>(1, stride)) {
    const BenchFrame fa = seq.frame(b - gap), fb = seq.frame(b);
    const auto pa = pose_of(fa.timestamp), pb = pose_of(fb.timestamp);
    if (!pa || !pb) continue;
    const PairAgreement p = pair_agreement(fa, *pa, fb, *pb, seq.intrinsics, seq.image_size);
    if (p.overlapping < 1000) continue;
    share_sum += p.share();
    medians.push_back(p.median_dz_m);
    ++out.pairs;
  }
  if (out.pairs == 0) return out;
  out.within_2cm = share_sum / double(out.pairs);
  std::nth_element(medians.begin(), medians.begin() + medians.size() / 2, medians.end());
  out.median_dz_m = medians[medians.size() / 2];
  return out;
}

}  // namespace semap::bench
