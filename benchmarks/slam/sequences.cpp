#include "sequences.hpp"

#include "io/synth_source.hpp"
#include "io/tum_source.hpp"

#include "slam/preprocess.hpp"
#include "synthetic_scene.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <random>
#include <stdexcept>

namespace semap::bench {
namespace {

// A frame of an engine source as the benchmarks take it (its images copied out of the cv::Mats).
BenchFrame bench_frame(const io::Frame& f) {
  BenchFrame b;
  b.timestamp = f.timestamp;
  b.gt = f.gt_pose;
  b.depth.assign(f.depth.begin<float>(), f.depth.end<float>());
  b.rgb.assign(f.rgb.data, f.rgb.data + f.rgb.total() * 3);
  b.rgba = slam::pack_rgba(b.rgb);
  return b;
}

// A TUM-layout folder read as `semap run` reads it (engine/io: associate.py pairing, frames stamped
// with the depth's time and ground truth interpolated there, camera.txt or the preset the folder's
// name implies, depth halved block-wise), with random access for the benchmark.
class TumLayout final : public Sequence {
public:
  TumLayout(const std::filesystem::path& dir, std::size_t max_frames, const SequenceOptions& options) {
    name = dir.filename().string();
    io::SourceOptions so;
    so.prefetch = false;
    so.labels = false;
    so.intrinsics_preset = options.intrinsics_preset;
    so.depth_registered = options.depth_registered;
    if (options.colour_time) so.pose_time = io::SourceOptions::PoseTime::colour;
    so.on_warning = [](const std::string& m) { std::cerr << "bench_slam: " << m << "\n"; };
    io::TumFolderContents folder = io::read_tum_folder(dir, so);
    if (options.gt_offset_s != 0 && std::filesystem::exists(dir / "groundtruth.txt")) {
      const auto trajectory = io::read_tum_trajectory(dir / "groundtruth.txt", so);
      for (auto& r : folder.records)
        r.gt_pose = io::interpolate_pose(trajectory, r.timestamp + options.gt_offset_s, so.max_pose_gap, so.max_time_difference);
    }
    const ImageSize full{std::uint32_t(folder.camera.width), std::uint32_t(folder.camera.height)};
    if (options.full_res) image_size = full;
    so.width = int(image_size.width);
    so.height = int(image_size.height);
    // Calibration probes (both 1 unless asked for).
    folder.camera.fx *= float(options.focal_scale);
    folder.camera.fy *= float(options.focal_scale);
    const double scale = folder.depth_scale / options.depth_scale;
    start_ = std::min(options.start, folder.records.size());
    count_ = folder.records.size() - start_;
    if (max_frames) count_ = std::min(count_, max_frames);
    source_ = std::make_unique<io::FileListSource>(std::move(folder.records), folder.camera, io::DepthEncoding::scaled,
                                                   scale, so, folder.description, folder.depth_registered);
    depth_registered = source_->depth_registered();
    const io::Intrinsics& k = source_->intrinsics();
    intrinsics = glm::vec4(k.fx, k.fy, k.cx, k.cy);
  }
  std::size_t size() const override { return count_; }
  BenchFrame frame(std::size_t i) const override {
    const io::Frame f = source_->read(start_ + i);
    return bench_frame(f);
  }

private:
  std::unique_ptr<io::FileListSource> source_;
  std::size_t start_ = 0, count_ = 0;
};

class SyntheticHandheld final : public Sequence {
public:
  SyntheticHandheld(std::size_t frames, std::uint32_t seed, bool noise, std::optional<bool> registered,
                    double speed = 1.0, double readout_s = 0.0)
      : frames_(frames), seed_(seed), noise_(noise), speed_(speed), readout_s_(readout_s) {
    name = "synthetic-handheld";
    depth_registered = registered.value_or(true);  // one camera renders both
    intrinsics = glm::vec4(262.5f, 262.5f, 159.5f, 119.5f);
  }
  std::size_t size() const override { return frames_; }
  static Eigen::Isometry3d pose(double t) {
    // Smooth handheld-like motion: ~0.25 m/s, sway and look-around of several degrees.
    const double x = 0.5 * std::sin(0.35 * t) + 0.05 * std::sin(2.1 * t);
    const double y = -0.15 + 0.1 * std::sin(0.5 * t + 1.0) + 0.02 * std::sin(3.3 * t);
    const double z = 0.2 + 0.4 * std::sin(0.23 * t + 0.5);
    const double yaw = 18.0 * std::sin(0.3 * t) + 2.0 * std::sin(1.7 * t);
    const double pitch = 8.0 * std::sin(0.41 * t + 0.3) + 1.5 * std::sin(2.3 * t);
    return test::synthetic_pose(x, y, z, yaw, pitch);
  }
  BenchFrame frame(std::size_t i) const override {
    BenchFrame f;
    f.timestamp = i / 30.0;
    f.gt = pose(speed_ * f.timestamp);
    // A rolling shutter: row y seen at the frame's time + ((y + 0.5) / height - 0.5) · readout.
    auto s = readout_s_ > 0.0
                 ? test::render_synthetic_rows(image_size.width, image_size.height, intrinsics,
                                               [&](double row) { return pose(speed_ * (f.timestamp + (row - 0.5) * readout_s_)); })
                 : test::render_synthetic(image_size.width, image_size.height, intrinsics, *f.gt);
    std::mt19937 rng(seed_ * 7919u + static_cast<std::uint32_t>(i));
    std::normal_distribution<float> n01(0.0f, 1.0f);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (auto& d : s.depth) {
      if (d <= 0.0f || !noise_) continue;
      const float sigma = 0.0012f + 0.0019f * (d - 0.4f) * (d - 0.4f);
      d = u(rng) < 0.02f ? 0.0f : d + sigma * n01(rng);
    }
    f.depth = std::move(s.depth);
    f.rgba = std::move(s.rgba);
    f.rgb.resize(f.rgba.size() * 3);
    for (std::size_t k = 0; k < f.rgba.size(); ++k)
      for (int c = 0; c < 3; ++c) f.rgb[3 * k + c] = static_cast<std::uint8_t>(f.rgba[k] >> (8 * c));
    return f;
  }

private:
  std::size_t frames_;
  std::uint32_t seed_;
  bool noise_;
  double speed_, readout_s_;
};

// A project room (engine/io synth: furniture, materials, the Kinect-like noise model with 2x2
// sensor-pixel averaging and correlated axial noise) along its handheld trajectory.
class SynthRoom final : public Sequence {
public:
  SynthRoom(std::size_t frames, std::uint64_t seed) : source_(options(frames, seed)) {
    name = "synth-room-" + std::to_string(seed);
    depth_registered = source_.depth_registered();
    const auto& k = source_.intrinsics();
    intrinsics = glm::vec4(k.fx, k.fy, k.cx, k.cy);
    frames_ = frames;
  }
  std::size_t size() const override { return frames_; }
  BenchFrame frame(std::size_t i) const override {
    const io::Frame f = source_.frame(i);
    return bench_frame(f);
  }

private:
  static io::SynthOptions options(std::size_t frames, std::uint64_t seed) {
    io::SynthOptions o;
    o.seed = seed;
    o.frames = frames;
    o.prefetch = false;
    return o;
  }
  io::SyntheticSource source_;
  std::size_t frames_ = 0;
};

}  // namespace

std::unique_ptr<Sequence> synthetic_room(std::size_t frames, std::uint64_t seed) {
  return std::make_unique<SynthRoom>(frames, seed);
}

std::unique_ptr<Sequence> open_tum_layout(const std::filesystem::path& dir, std::size_t max_frames,
                                          const SequenceOptions& options) {
  return std::make_unique<TumLayout>(dir, max_frames, options);
}

std::unique_ptr<Sequence> synthetic_handheld(std::size_t frames, const SequenceOptions& options, std::uint32_t seed) {
  return std::make_unique<SyntheticHandheld>(frames, seed, options.noise, options.depth_registered,
                                             options.synthetic_speed, options.synthetic_readout_s);
}

}  // namespace semap::bench
