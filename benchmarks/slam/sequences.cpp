#include "sequences.hpp"

#include "io/synth_source.hpp"

#include "slam/preprocess.hpp"
#include "synthetic_scene.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

namespace semap::bench {
namespace {

std::vector<std::pair<double, std::string>> read_list(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<std::pair<double, std::string>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t;
    std::string f;
    if (s >> t >> f) out.emplace_back(t, f);
  }
  return out;
}

class TumLayout final : public Sequence {
public:
  TumLayout(const std::filesystem::path& dir, std::size_t max_frames, const SequenceOptions& options) : dir_(dir) {
    name = dir.filename().string();
    rgb_ = read_list(dir / "rgb.txt");
    depth_ = read_list(dir / "depth.txt");
    std::ifstream gt(dir / "groundtruth.txt");
    std::string line;
    while (std::getline(gt, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream s(line);
      double t, tx, ty, tz, qx, qy, qz, qw;
      if (!(s >> t >> tx >> ty >> tz >> qx >> qy >> qz >> qw)) continue;
      Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
      p.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
      p.translation() = Eigen::Vector3d(tx, ty, tz);
      gt_.emplace(t, p);
    }
    std::map<std::string, double> cam;
    std::ifstream c(dir / "camera.txt");
    while (std::getline(c, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream s(line);
      std::string key;
      double v;
      if (s >> key >> v) cam[key] = v;
    }
    full_ = {static_cast<std::uint32_t>(cam.at("width")), static_cast<std::uint32_t>(cam.at("height"))};
    if (options.full_res) image_size = full_;
    scale_ = cam.count("depth_scale") ? cam.at("depth_scale") : 5000.0;
    const double f = double(image_size.width) / full_.width;
    // Calibration probes (both 1 unless asked for).
    const double focal = options.focal_scale;
    scale_ /= options.depth_scale;
    cam.at("fx") *= focal;
    cam.at("fy") *= focal;
    intrinsics = glm::vec4(cam.at("fx") * f, cam.at("fy") * f, (cam.at("cx") + 0.5) * f - 0.5, (cam.at("cy") + 0.5) * f - 0.5);
    count_ = std::min(rgb_.size(), depth_.size());
    if (max_frames) count_ = std::min(count_, max_frames);
  }
  std::size_t size() const override { return count_; }
  BenchFrame frame(std::size_t i) const override {
    BenchFrame f;
    f.timestamp = depth_[i].first;
    const cv::Mat raw = cv::imread((dir_ / depth_[i].second).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat bgr = cv::imread((dir_ / rgb_[i].second).string(), cv::IMREAD_COLOR);
    if (raw.empty() || bgr.empty()) throw std::runtime_error("cannot read frame " + std::to_string(i));
    const cv::Size size(int(image_size.width), int(image_size.height));
    // Depth halved as engine/io does for `semap run` (block mean around the block's median,
    // invalid-aware), so the benchmark measures what users get; colour by area.
    cv::Mat metres(raw.size(), CV_32FC1), c, rgb;
    for (int k = 0; k < int(raw.total()); ++k) {
      const std::uint16_t v = raw.at<std::uint16_t>(k);
      metres.at<float>(k) = (v == 0 || v == 65535) ? 0.0f : float(v / scale_);
    }
    const cv::Mat d = raw.cols == size.width ? metres : io::downsample_depth(metres, raw.cols / size.width);
    if (bgr.size() == size) c = bgr;
    else cv::resize(bgr, c, size, 0, 0, cv::INTER_AREA);
    cv::cvtColor(c, rgb, cv::COLOR_BGR2RGB);
    f.depth.assign(d.begin<float>(), d.end<float>());
    f.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
    f.rgba = slam::pack_rgba(f.rgb);
    const auto it = gt_.lower_bound(f.timestamp - 0.02);
    if (it != gt_.end() && std::abs(it->first - f.timestamp) <= 0.02) f.gt = it->second;
    return f;
  }

private:
  std::filesystem::path dir_;
  std::vector<std::pair<double, std::string>> rgb_, depth_;
  std::map<double, Eigen::Isometry3d> gt_;
  ImageSize full_;
  double scale_ = 5000.0;
  std::size_t count_ = 0;
};

class SyntheticHandheld final : public Sequence {
public:
  SyntheticHandheld(std::size_t frames, std::uint32_t seed, bool noise) : frames_(frames), seed_(seed), noise_(noise) {
    name = "synthetic-handheld";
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
    f.gt = pose(f.timestamp);
    auto s = test::render_synthetic(image_size.width, image_size.height, intrinsics, *f.gt);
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
};

// A project room (engine/io synth: furniture, materials, the Kinect-like noise model with 2x2
// sensor-pixel averaging and correlated axial noise) along its handheld trajectory.
class SynthRoom final : public Sequence {
public:
  SynthRoom(std::size_t frames, std::uint64_t seed) : source_(options(frames, seed)) {
    name = "synth-room-" + std::to_string(seed);
    const auto& k = source_.intrinsics();
    intrinsics = glm::vec4(k.fx, k.fy, k.cx, k.cy);
    frames_ = frames;
  }
  std::size_t size() const override { return frames_; }
  BenchFrame frame(std::size_t i) const override {
    const io::Frame f = source_.frame(i);
    BenchFrame b;
    b.timestamp = f.timestamp;
    b.gt = f.gt_pose;
    b.depth.assign(f.depth.begin<float>(), f.depth.end<float>());
    b.rgb.assign(f.rgb.data, f.rgb.data + f.rgb.total() * 3);
    b.rgba = slam::pack_rgba(b.rgb);
    return b;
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
  return std::make_unique<SyntheticHandheld>(frames, seed, options.noise);
}

}  // namespace semap::bench
