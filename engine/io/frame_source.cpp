#include "io/frame_source.hpp"

#include "base/checks.hpp"
#include "base/classes.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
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

std::string read_text_file(const std::filesystem::path& file, std::size_t max_bytes) {
  return semap::read_text_file<IoError>(file, max_bytes);
}

CameraFile parse_camera_file(std::string_view text, const std::string& file) {
  CameraFile cam{{0, 0, 0, 0, 0, 0}, std::nullopt, std::nullopt};
  std::map<std::string, std::pair<double, int>> values;  // key -> (value, line)
  int line_no = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string line(text.substr(at, end - at));
    at = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string key, token, rest;
    if (!(ls >> key)) continue;
    // strtod, not operator>>: "inf", "nan" and 1e999 are read as what they are and then fail the
    // range check with a message that says so.
    char* parsed_to = nullptr;
    const double value = (ls >> token) ? std::strtod(token.c_str(), &parsed_to) : 0.0;
    if (token.empty() || parsed_to != token.c_str() + token.size() || (ls >> rest))
      throw IoError(file + ":" + std::to_string(line_no) + ": expected 'key number', got '" + clip(line) + "'");
    if (const auto it = values.find(key); it != values.end())
      throw IoError(file + ":" + std::to_string(line_no) + ": '" + clip(key) + "' is given twice (first on line " +
                    std::to_string(it->second.second) + ")");
    values[key] = {value, line_no};
  }
  for (const char* key : {"width", "height", "fx", "fy", "cx", "cy"})
    if (!values.count(key)) throw IoError(file + ": camera file needs width, height, fx, fy, cx and cy (no " + key + ")");
  const auto get = [&](const char* key, double lo, double hi) {
    const auto& [v, line] = values.at(key);
    return check_range<IoError>(v, lo, hi, key, file, line);
  };
  const auto whole = [&](const char* key) {
    const double v = get(key, 1, kMaxImageSide);
    if (v != std::floor(v))
      throw IoError(where(file, values.at(key).second) + ": " + key + " = " + number_text(v) + " is not a whole number");
    return int(v);
  };
  Intrinsics& k = cam.intrinsics;
  k.width = whole("width");
  k.height = whole("height");
  // Focal lengths in pixels; the principal point within one image size of the image.
  k.fx = float(get("fx", kMinFocal, kMaxFocal));
  k.fy = float(get("fy", kMinFocal, kMaxFocal));
  k.cx = float(get("cx", -k.width, 2.0 * k.width));
  k.cy = float(get("cy", -k.height, 2.0 * k.height));
  if (values.count("depth_scale")) cam.depth_scale = get("depth_scale", kMinDepthScale, kMaxDepthScale);
  if (values.count("depth_registered")) {
    const auto& [v, line] = values.at("depth_registered");
    if (v != 0.0 && v != 1.0)
      throw IoError(where(file, line) + ": depth_registered = " + number_text(v) +
                    " must be 1 (depth registered to colour) or 0 (not registered)");
    cam.depth_registered = v == 1.0;
  }
  return cam;
}

CameraFile read_camera_file(const std::filesystem::path& file) {
  return parse_camera_file(read_text_file(file), file.string());
}

void write_camera_file(const std::filesystem::path& file, const Intrinsics& k, double depth_scale,
                       const std::string& comment) {
  std::ofstream out(file);
  if (!out) throw IoError(file.string() + ": cannot write camera file");
  char buf[256];
  std::snprintf(buf, sizeof buf, "width %d\nheight %d\nfx %.6g\nfy %.6g\ncx %.6g\ncy %.6g\ndepth_scale %.6g\n", k.width,
                k.height, double(k.fx), double(k.fy), double(k.cx), double(k.cy), depth_scale);
  out << "# " << comment << "\n" << buf;
  out.close();
  if (!out) throw IoError(file.string() + ": error writing camera file (disk full?)");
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
  if (w > kMaxImageSide || h > kMaxImageSide)
    throw IoError(file.string() + ": PGM declares " + std::to_string(w) + "x" + std::to_string(h) +
                  " pixels; each side must be in [1, " + std::to_string(kMaxImageSide) + "]");
  in.get();  // the single whitespace after maxval
  cv::Mat out(h, w, CV_16UC1);
  std::vector<unsigned char> bytes(std::size_t(w) * h * 2);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
    throw IoError(file.string() + ": truncated PGM (expected " + std::to_string(bytes.size()) + " bytes of pixels)");
  for (int i = 0; i < w * h; ++i)  // little-endian, whatever the PGM header implies
    out.at<std::uint16_t>(i / w, i % w) = std::uint16_t(bytes[2 * i] | (bytes[2 * i + 1] << 8));
  return out;
}

namespace {

std::vector<std::uint8_t> read_image_bytes(const std::filesystem::path& file, const std::string& what,
                                           const char* kind) {
  if (!std::filesystem::exists(file)) throw IoError(what + ": " + kind + " image missing");
  if (std::filesystem::is_directory(file)) throw IoError(what + ": " + kind + " image is a folder");
  const std::string bytes = read_text_file(file, std::size_t{1} << 30);
  return {bytes.begin(), bytes.end()};
}

// The formats the frame sources read: PNG (TUM, ICL-NUIM, 7-Scenes, labels), JPEG (SUN RGB-D,
// re-encoded TUM colour), PNM (NYU dumps) and BMP. Anything else never reaches cv::imdecode: it
// would try every decoder OpenCV was built with, and some (the DICOM reader) abort the process on
// malformed input (found by tests/fuzz/fuzz_image).
bool pnm_magic(std::span<const std::uint8_t> b) { return b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6'; }

bool readable_format(std::span<const std::uint8_t> b) {
  static constexpr std::uint8_t png[4] = {0x89, 'P', 'N', 'G'};
  if (b.size() >= 4 && std::equal(png, png + 4, b.begin())) return true;
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return true;  // JPEG
  if (pnm_magic(b)) return true;                                                      // PBM / PGM / PPM
  return b.size() >= 2 && b[0] == 'B' && b[1] == 'M';                                 // BMP
}

// Decodes with OpenCV after checking the format and a PNG's declared size (an image of
// 2^31 x 2^31 pixels is refused before anything is allocated) and, for every format, the decoded size.
cv::Mat decode_checked(std::span<const std::uint8_t> bytes, const std::string& what, const char* kind) {
  if (!bytes.empty() && !readable_format(bytes))
    throw IoError(what + ": cannot decode " + kind + " image (not a PNG, JPEG, PNM or BMP file)");
  // A header's declared sides, refused before OpenCV allocates for them.
  const auto refuse_declared = [&](std::uint64_t w, std::uint64_t h) {
    throw IoError(what + ": " + kind + " image declares " + std::to_string(w) + "x" + std::to_string(h) +
                  " pixels; each side must be in [1, " + std::to_string(kMaxImageSide) + "]");
  };
  const auto check_declared = [&](std::uint64_t w, std::uint64_t h) {
    if (w > std::uint64_t(kMaxImageSide) || h > std::uint64_t(kMaxImageSide)) refuse_declared(w, h);
  };
  static constexpr std::uint8_t png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= 8 && std::equal(png, png + 8, bytes.begin())) {
    if (bytes.size() < 24) throw IoError(what + ": cannot decode " + kind + " image (truncated PNG header)");
    const auto be32 = [&](std::size_t at) {
      return std::uint32_t(bytes[at]) << 24 | std::uint32_t(bytes[at + 1]) << 16 | std::uint32_t(bytes[at + 2]) << 8 |
             std::uint32_t(bytes[at + 3]);
    };
    const std::uint32_t w = be32(16), h = be32(20);
    if (w == 0 || h == 0) refuse_declared(w, h);
    check_declared(w, h);
  }
  if (pnm_magic(bytes)) {
    // A PNM header is text: width and height after the magic, between whitespace and # comments.
    // OpenCV's own cap (2^30 pixels) lets a 22-byte file declare 3114x222222 16-bit pixels and
    // allocate 4 GB (found by tests/fuzz/fuzz_image), so the sides are checked first.
    std::size_t at = 2;
    auto skip_blanks = [&] {
      while (at < bytes.size() && (bytes[at] == '#' || bytes[at] == ' ' || (bytes[at] >= '\t' && bytes[at] <= '\r')))
        if (bytes[at++] == '#')
          while (at < bytes.size() && bytes[at] != '\n') ++at;
    };
    std::uint64_t side[2] = {0, 0};
    for (std::uint64_t& v : side) {
      skip_blanks();
      for (; at < bytes.size() && bytes[at] >= '0' && bytes[at] <= '9'; ++at)
        if (v < 100'000'000'000u) v = v * 10 + (bytes[at] - '0');  // exact up to 12 digits, no overflow
    }
    check_declared(side[0], side[1]);
  }
  cv::Mat img;
  if (!bytes.empty()) {
    try {
      img = cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8UC1, const_cast<std::uint8_t*>(bytes.data())),
                         cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      img.release();
    }
  }
  if (img.empty()) throw IoError(what + ": cannot decode " + kind + " image");
  if (img.cols > kMaxImageSide || img.rows > kMaxImageSide || img.dims != 2)
    throw IoError(what + ": " + kind + " image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                  "; each side must be in [1, " + std::to_string(kMaxImageSide) + "]");
  return img;
}

}  // namespace

cv::Mat decode_rgb(std::span<const std::uint8_t> bytes, const std::string& what) {
  cv::Mat img = decode_checked(bytes, what, "colour");
  if (img.depth() != CV_8U)
    throw IoError(what + ": colour image must be 8-bit, not " + std::to_string(8 * img.elemSize1()) + "-bit");
  cv::Mat rgb;
  if (img.channels() == 3) cv::cvtColor(img, rgb, cv::COLOR_BGR2RGB);
  else if (img.channels() == 4) cv::cvtColor(img, rgb, cv::COLOR_BGRA2RGB);
  else if (img.channels() == 1) cv::cvtColor(img, rgb, cv::COLOR_GRAY2RGB);
  else throw IoError(what + ": colour image has " + std::to_string(img.channels()) + " channels");
  return rgb;
}

cv::Mat decode_depth_u16(std::span<const std::uint8_t> bytes, const std::string& what) {
  cv::Mat img = decode_checked(bytes, what, "depth");
  if (img.type() != CV_16UC1)
    throw IoError(what + ": depth image must be 16-bit single-channel, got " + std::to_string(8 * img.elemSize1()) +
                  "-bit with " + std::to_string(img.channels()) + " channel(s)");
  return img;
}

cv::Mat decode_labels(std::span<const std::uint8_t> bytes, const std::string& what) {
  cv::Mat img = decode_checked(bytes, what, "label");
  if (img.type() != CV_8UC1) throw IoError(what + ": label image must be 8-bit single-channel class ids");
  double lo = 0, hi = 0;
  cv::Point at;
  cv::minMaxLoc(img, &lo, &hi, nullptr, &at);
  if (hi > double(class_count - 1))
    throw IoError(what + ": unknown class id " + std::to_string(int(hi)) + " at pixel (" + std::to_string(at.x) + ", " +
                  std::to_string(at.y) + "); ids are 0.." + std::to_string(class_count - 1));
  return img;
}

cv::Mat read_rgb(const std::filesystem::path& file, const std::string& frame) {
  const std::string what = file.string() + " (" + frame + ")";
  return decode_rgb(read_image_bytes(file, what, "colour"), what);
}

cv::Mat read_depth_u16(const std::filesystem::path& file, const std::string& frame) {
  const std::string what = file.string() + " (" + frame + ")";
  return decode_depth_u16(read_image_bytes(file, what, "depth"), what);
}

cv::Mat read_labels(const std::filesystem::path& file, const std::string& frame) {
  const std::string what = file.string() + " (" + frame + ")";
  return decode_labels(read_image_bytes(file, what, "label"), what);
}

void warn(const SourceOptions& options, const std::string& message) {
  if (options.on_warning) options.on_warning(message);
  else std::cerr << "semap: warning: " << message << "\n";
}

}  // namespace semap::io
