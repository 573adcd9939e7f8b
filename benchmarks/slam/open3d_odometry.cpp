#include "open3d_odometry.hpp"

#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/pipelines/odometry/Odometry.h>
#include <open3d/utility/Logging.h>
#include <open3d/utility/Parallel.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>

namespace semap::bench {
namespace {

// Depth beyond this is dropped when the RGBDImage is built. It equals OdometryOption's default
// depth_max (4 m), so the truncation and the odometry's own depth gate agree; Kinect-class depth
// is too noisy past it to help the geometric term anyway.
constexpr double kDepthTruncM = 4.0;

std::shared_ptr<open3d::geometry::RGBDImage> to_rgbd(const BenchFrame& f, const ImageSize& size) {
  const int w = int(size.width), h = int(size.height);
  open3d::geometry::Image color, depth;
  color.Prepare(w, h, 3, 1);
  std::memcpy(color.data_.data(), f.rgb.data(), color.data_.size());
  // Depth is already in metres, so it goes in as a float image with depth_scale 1; invalid
  // pixels are 0 in both conventions.
  depth.Prepare(w, h, 1, 4);
  std::memcpy(depth.data_.data(), f.depth.data(), depth.data_.size());
  // The hybrid term needs a single-channel float intensity image, hence convert_rgb_to_intensity.
  return open3d::geometry::RGBDImage::CreateFromColorAndDepth(color, depth, 1.0, kDepthTruncM, true);
}

}  // namespace

Open3dOdometry open3d_odometry(const Sequence& seq, bool verbose) {
  Open3dOdometry out;
  if (seq.size() == 0) return out;
  const open3d::camera::PinholeCameraIntrinsic intrinsic(int(seq.image_size.width), int(seq.image_size.height),
                                                          seq.intrinsics.x, seq.intrinsics.y, seq.intrinsics.z,
                                                          seq.intrinsics.w);
  const open3d::pipelines::odometry::RGBDOdometryJacobianFromHybridTerm jacobian;
  const open3d::pipelines::odometry::OdometryOption option;  // defaults: {20,10,5} iterations, 3 cm gate, 0–4 m
  // Open3D warns on every pair it cannot register; failures are counted here instead.
  const auto verbosity = open3d::utility::GetVerbosityLevel();
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);

  BenchFrame f = seq.frame(0);
  // The estimate starts where the ground truth does, so its positions are directly comparable
  // before any alignment (which is how the convention below was checked).
  Eigen::Isometry3d pose = f.gt.value_or(Eigen::Isometry3d::Identity());
  out.estimate.push_back({f.timestamp, pose});
  if (f.gt) out.ground_truth.push_back({f.timestamp, *f.gt});
  auto previous = to_rgbd(f, seq.image_size);
  // The last good relative motion stands in for a failed pair (a constant-velocity guess);
  // identity until the first success.
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  double total_s = 0;
  for (std::size_t i = 1; i < seq.size(); ++i) {
    f = seq.frame(i);
    const auto t0 = std::chrono::steady_clock::now();
    auto current = to_rgbd(f, seq.image_size);
    // Source = the new frame, target = the previous one. Open3D returns the transform that takes
    // source camera coordinates to target camera coordinates, i.e. inverse(P_prev) · P_cur for
    // camera-to-world poses P, so the new pose is P_prev · T. Checked on 7scenes-a's first 40
    // frames before alignment: P_prev · T stays within 2 cm / 1.1° of the ground truth while the
    // camera moves 9 cm; P_prev · inverse(T) ends 17 cm / 7.5° off. (The aligned ATE barely tells
    // the two apart over so short a stretch, 0.86 vs 0.85 cm; the RPE does, 2.7 vs 6.8 mm.)
    const auto [ok, transform, information] = open3d::pipelines::odometry::ComputeRGBDOdometry(
        *current, *previous, intrinsic, Eigen::Matrix4d::Identity(), jacobian, option);
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    (void)information;
    if (ok) {
      motion.matrix() = transform;
    } else {
      ++out.failures;
    }
    pose = pose * motion;
    out.estimate.push_back({f.timestamp, pose});
    if (f.gt) out.ground_truth.push_back({f.timestamp, *f.gt});
    if (verbose)
      std::cerr << seq.name << " open3d " << i << (ok ? " ok" : " FAIL") << " err "
                << (f.gt ? (f.gt->translation() - pose.translation()).norm() : -1.0) << " rot err "
                << (f.gt ? Eigen::AngleAxisd((f.gt->inverse() * pose).linear()).angle() * 57.2958 : -1.0) << "\n";
    previous = std::move(current);
  }
  open3d::utility::SetVerbosityLevel(verbosity);
  // Recorded with the timing because it decides it on a shared box: on the 2-core machine under
  // load ~7, 2 OpenMP threads took 1194 ms per frame and 1 thread 113 ms (threads waiting at
  // barriers while the other core is busy, most likely), so time it there with OMP_NUM_THREADS=1.
  out.threads = open3d::utility::EstimateMaxThreads();
  out.pairs = seq.size() - 1;
  out.ms_per_frame = out.pairs ? 1000.0 * total_s / double(out.pairs) : 0.0;
  return out;
}

}  // namespace semap::bench
