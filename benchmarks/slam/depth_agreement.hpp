// A check of a trajectory that needs no ground truth: frame b's depth, placed by the
// trajectory's relative pose into frame a = b - gap, should land on frame a's depth wherever the
// two frames see the same surface. The share of b's points that land within 2 cm of a's depth
// (over those that land on a valid depth pixel of a) measures how consistent the poses are with
// the images themselves; it is how the benchmark tells a tracker's drift from errors in a
// sequence's ground truth (7scenes-a's is KinectFusion's own estimate, not a measurement).
#pragma once

#include "export/trajectory.hpp"
#include "sequences.hpp"

#include <cstddef>

namespace semap::bench {

struct DepthAgreement {
  double within_2cm = 0;    // mean over pairs of the share of b's overlapping points within 2 cm of a's depth
  double median_dz_m = 0;   // median over pairs of the median |dz| of the points within 10 cm
  std::size_t pairs = 0;    // pairs with both poses and at least 1000 overlapping points
};

// One pair: frame b placed at b_to_world against frame a at a_to_world.
struct PairAgreement {
  std::size_t overlapping = 0, within_2cm = 0;  // b's points landing on a valid depth of a; of them within 2 cm
  double median_dz_m = 0;                       // median |dz| of those within 10 cm
  double share() const { return overlapping ? double(within_2cm) / double(overlapping) : 0.0; }
};
PairAgreement pair_agreement(const BenchFrame& a, const Eigen::Isometry3d& a_to_world, const BenchFrame& b,
                             const Eigen::Isometry3d& b_to_world, glm::vec4 intrinsics, ImageSize size);

// Pairs (b - gap, b) for b = gap, gap + stride, ... below seq.size(); poses matched to the
// frames by timestamp. The frames are read from seq (two per pair).
DepthAgreement depth_agreement(const Sequence& seq, const exporter::Trajectory& camera_to_world, std::size_t gap,
                               std::size_t stride);

}  // namespace semap::bench
