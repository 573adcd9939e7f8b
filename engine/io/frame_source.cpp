#include "io/frame_source.hpp"

#include "base/classes.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <fstream>
#include <iostream>
#include <sstream>

namespace semap::io {

namespace {

struct Preset {
  const char* name;
  Intrinsics k;
};

// 640x480 intrinsics as published by each dataset.
constexpr std::array<Preset, 6> presets{{
    {"kinect", {525.0f, 525.0f, 319.5f, 239.5f, 640, 480}},
    {"freiburg1", {517.3f, 516.5f, 318.6f, 255.3f, 640, 480}},
    {"freiburg2", {520.9f, 521.0f, 325.1f, 249.7f, 640, 480}},
    {"freiburg3", {535.4f, 539.2f, 320.1f, 247.6f, 640, 480}},
    {"icl", {481.2f, 480.0f, 319.5f, 239.5f, 640, 480}},
    {"nyu", {518.858f, 519.470f, 325.582f, 253.736f, 640, 480}},
}};

}  // namespace

Intrinsics intrinsics_preset(const std::string& name) {
  for (const auto& p : presets)
    if (name == p.name) return p.k;
  std::string known;
  for (const auto& p : presets) known += std::string(known.empty() ? "" : ", ") + p.name;
  throw IoError("unknown intrinsics preset '" + name + "' (known: " + known + ")");
}

std::vector<std::string> intrinsics_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : presets) names.emplace_back(p.name);
  return names;
}

CameraFile read_camera_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw IoError(file.string() + ": cannot open camera file");
  CameraFile cam{{0, 0, 0, 0, 0, 0}, std::nullopt};
  bool fx = false, fy = false, cx = false, cy = false, w = false, h = false;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string key;
    double value = 0;
    if (!(ls >> key)) continue;
    if (!(ls >> value)) throw IoError(file.string() + ":" + std::to_string(line_no) + ": expected 'key number'");
    if (key == "fx") cam.intrinsics.fx = float(value), fx = true;
    else if (key == "fy") cam.intrinsics.fy = float(value), fy = true;
    else if (key == "cx") cam.intrinsics.cx = float(value), cx = true;
    else if (key == "cy") cam.intrinsics.cy = float(value), cy = true;
    else if (key == "width") cam.intrinsics.width = int(value), w = true;
    else if (key == "height") cam.intrinsics.height = int(value), h = true;
    else if (key == "depth_scale") cam.depth_scale = value;
  }
  if (!(fx && fy && cx && cy && w && h))
    throw IoError(file.string() + ": camera file needs width, height, fx, fy, cx and cy");
  if (cam.intrinsics.width <= 0 || cam.intrinsics.height <= 0 || cam.intrinsics.fx <= 0 || cam.intrinsics.fy <= 0)
    throw IoError(file.string() + ": camera file has a non-positive size or focal length");
  return cam;
}

void write_camera_file(const std::filesystem::path& file, const Intrinsics& k, double depth_scale,
                       const std::string& comment) {
  std::ofstream out(file);
  if (!out) throw IoError(file.string() + ": cannot write camera file");
  char buf[256];
  std::snprintf(buf, sizeof buf, "width %d\nheight %d\nfx %.6g\nfy %.6g\ncx %.6g\ncy %.6g\ndepth_scale %.6g\n", k.width,
                k.height, double(k.fx), double(k.fy), double(k.cx), double(k.cy), depth_scale);
  out << "# " << comment << "\n" << buf;
}

Intrinsics scale_intrinsics(const Intrinsics& k, int factor) {
  const float s = float(factor);
  // A block of `factor` pixels becomes one whose centre is the block's centre.
  return {k.fx / s, k.fy / s, (k.cx + 0.5f) / s - 0.5f, (k.cy + 0.5f) / s - 0.5f, k.width / factor, k.height / factor};
}

int resample_factor(int width, int height, int target_width, int target_height, const std::string& what) {
  if (width == target_width && height == target_height) return 1;
  if (target_width > 0 && target_height > 0 && width % target_width == 0 && height % target_height == 0 &&
      width / target_width == height / target_height)
    return width / target_width;
  throw IoError(what + ": " + std::to_string(width) + "x" + std::to_string(height) + " cannot be brought to " +
                std::to_string(target_width) + "x" + std::to_string(target_height) + " by an integer factor");
}

cv::Mat downsample_rgb(const cv::Mat& rgb, int factor) {
  if (factor == 1) return rgb;
  cv::Mat out;
  cv::resize(rgb, out, cv::Size(rgb.cols / factor, rgb.rows / factor), 0, 0, cv::INTER_AREA);
  return out;
}

cv::Mat downsample_depth(const cv::Mat& depth_m, int factor) {
  if (factor == 1) return depth_m;
  CV_Assert(depth_m.type() == CV_32FC1);
  cv::Mat out(depth_m.rows / factor, depth_m.cols / factor, CV_32FC1);
  std::vector<float> block;
  block.reserve(std::size_t(factor) * factor);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      block.clear();
      for (int dy = 0; dy < factor; ++dy) {
        const float* row = depth_m.ptr<float>(y * factor + dy) + x * factor;
        for (int dx = 0; dx < factor; ++dx)
          if (row[dx] > 0.0f) block.push_back(row[dx]);
      }
      if (block.empty()) {
        out.at<float>(y, x) = 0.0f;
        continue;
      }
      std::sort(block.begin(), block.end());
      const float median = block[(block.size() - 1) / 2];
      const float tolerance = 0.01f + 0.02f * median;  // same surface: within 1 cm + 2 %
      float sum = 0.0f;
      int n = 0;
      for (float d : block)
        if (std::abs(d - median) <= tolerance) sum += d, ++n;
      out.at<float>(y, x) = sum / float(n);
    }
  return out;
}

cv::Mat downsample_labels(const cv::Mat& labels, int factor) {
  if (factor == 1 || labels.empty()) return labels;
  CV_Assert(labels.type() == CV_8UC1);
  cv::Mat out(labels.rows / factor, labels.cols / factor, CV_8UC1);
  std::array<int, 256> count{};
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      count.fill(0);
      // Majority of the block; ties go to the first pixel in scan order.
      int best = labels.at<std::uint8_t>(y * factor, x * factor), best_count = 0;
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const int l = labels.at<std::uint8_t>(y * factor + dy, x * factor + dx);
          if (++count[l] > best_count) best = l, best_count = count[l];
        }
      out.at<std::uint8_t>(y, x) = std::uint8_t(best);
    }
  return out;
}

cv::Mat decode_scaled_depth(const cv::Mat& raw, double depth_scale, const std::vector<std::uint16_t>& invalid) {
  CV_Assert(raw.type() == CV_16UC1);
  cv::Mat out(raw.size(), CV_32FC1);
  const float inv = float(1.0 / depth_scale);
  for (int y = 0; y < raw.rows; ++y) {
    const auto* in = raw.ptr<std::uint16_t>(y);
    auto* o = out.ptr<float>(y);
    for (int x = 0; x < raw.cols; ++x) {
      const bool bad = std::find(invalid.begin(), invalid.end(), in[x]) != invalid.end();
      o[x] = bad ? 0.0f : float(in[x]) * inv;
    }
  }
  return out;
}

cv::Mat decode_sun_depth(const cv::Mat& raw) {
  CV_Assert(raw.type() == CV_16UC1);
  cv::Mat out(raw.size(), CV_32FC1);
  for (int y = 0; y < raw.rows; ++y)
    for (int x = 0; x < raw.cols; ++x) {
      const std::uint16_t v = raw.at<std::uint16_t>(y, x);
      const std::uint16_t mm = std::uint16_t((v >> 3) | (v << 13));  // SUN RGB-D's bit rotation
      out.at<float>(y, x) = (mm == 0 || mm > 12000) ? 0.0f : float(mm) * 0.001f;  // > 12 m: no reading
    }
  return out;
}

cv::Mat decode_nyu_disparity(const cv::Mat& raw_disparity) {
  CV_Assert(raw_disparity.type() == CV_16UC1);
  // NYU Depth v2 toolbox (camera_params.m): depth = 351.3 / (1092.5 - disparity); 2047 = no reading.
  constexpr float p1 = 351.3f, p2 = 1092.5f;
  cv::Mat out(raw_disparity.size(), CV_32FC1);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      const float d = float(raw_disparity.at<std::uint16_t>(y, x));
      const float z = (d >= 2047.0f || d >= p2) ? 0.0f : p1 / (p2 - d);
      out.at<float>(y, x) = (z > 0.0f && z < 10.0f) ? z : 0.0f;
    }
  return out;
}

cv::Mat read_nyu_pgm(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw IoError(file.string() + ": cannot open");
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  in >> magic >> w >> h >> maxval;
  if (magic != "P5" || w <= 0 || h <= 0 || maxval < 256 || maxval > 65535)
    throw IoError(file.string() + ": not a 16-bit binary PGM (NYU raw depth)");
  in.get();  // the single whitespace after maxval
  cv::Mat out(h, w, CV_16UC1);
  std::vector<unsigned char> bytes(std::size_t(w) * h * 2);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
    throw IoError(file.string() + ": truncated PGM (expected " + std::to_string(bytes.size()) + " bytes of pixels)");
  for (int i = 0; i < w * h; ++i)  // little-endian, whatever the PGM header implies
    out.at<std::uint16_t>(i / w, i % w) = std::uint16_t(bytes[2 * i] | (bytes[2 * i + 1] << 8));
  return out;
}

cv::Mat read_rgb(const std::filesystem::path& file, const std::string& frame) {
  if (!std::filesystem::exists(file)) throw IoError(file.string() + " (" + frame + "): colour image missing");
  cv::Mat img = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (img.empty()) throw IoError(file.string() + " (" + frame + "): cannot decode colour image");
  if (img.depth() != CV_8U)
    throw IoError(file.string() + " (" + frame + "): colour image must be 8-bit, not " +
                  std::to_string(8 * img.elemSize1()) + "-bit");
  cv::Mat rgb;
  if (img.channels() == 3) cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  else if (img.channels() == 4) cv::cvtColor(img, rgb, cv::COLOR_BGRA2RGB);
  else if (img.channels() == 1) cv::cvtColor(img, rgb, cv::COLOR_GRAY2RGB);
  else throw IoError(file.string() + " (" + frame + "): colour image has " + std::to_string(img.channels()) + " channels");
  return rgb;
}

cv::Mat read_depth_u16(const std::filesystem::path& file, const std::string& frame) {
  if (!std::filesystem::exists(file)) throw IoError(file.string() + " (" + frame + "): depth image missing");
  cv::Mat img = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (img.empty()) throw IoError(file.string() + " (" + frame + "): cannot decode depth image");
  if (img.type() != CV_16UC1)
    throw IoError(file.string() + " (" + frame + "): depth image must be 16-bit single-channel, got " +
                  std::to_string(8 * img.elemSize1()) + "-bit with " + std::to_string(img.channels()) + " channel(s)");
  return img;
}

cv::Mat read_labels(const std::filesystem::path& file, const std::string& frame) {
  if (!std::filesystem::exists(file)) throw IoError(file.string() + " (" + frame + "): label image missing");
  cv::Mat img = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (img.empty()) throw IoError(file.string() + " (" + frame + "): cannot decode label image");
  if (img.type() != CV_8UC1)
    throw IoError(file.string() + " (" + frame + "): label image must be 8-bit single-channel class ids");
  double lo = 0, hi = 0;
  cv::Point at;
  cv::minMaxLoc(img, &lo, &hi, nullptr, &at);
  if (hi > double(class_count - 1))
    throw IoError(file.string() + " (" + frame + "): unknown class id " + std::to_string(int(hi)) + " at pixel (" +
                  std::to_string(at.x) + ", " + std::to_string(at.y) + "); ids are 0.." +
                  std::to_string(class_count - 1));
  return img;
}

void warn(const SourceOptions& options, const std::string& message) {
  if (options.on_warning) options.on_warning(message);
  else std::cerr << "semap: warning: " << message << "\n";
}

}  // namespace semap::io
