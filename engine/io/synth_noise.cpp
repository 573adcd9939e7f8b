#include "io/synth_noise.hpp"

#include "io/synth_random.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace semap::io::synth {

namespace {

// Approximately standard normal from a counter (sum of four 16-bit uniforms, Irwin-Hall, scaled
// to unit variance): the same pixel and seed always give the same value, and it is cheap.
float hashed_normal(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  const std::uint64_t h = hash(seed, a, b);
  const float sum = float(h & 0xffff) + float((h >> 16) & 0xffff) + float((h >> 32) & 0xffff) + float(h >> 48);
  return (sum * (1.0f / 65536.0f) - 2.0f) * 1.7320508f;
}

// Display response: soft shoulder 1 - exp(-1.4 v) for v in [0, 4] (linear light after gain).
struct ToneTable {
  static constexpr int size = 4096;
  static constexpr float max_v = 4.0f;
  std::array<float, size + 1> tone{};
  std::array<std::uint8_t, size + 1> srgb{};  // [0, 1] -> 8-bit sRGB
  ToneTable() {
    for (int i = 0; i <= size; ++i) {
      tone[i] = 1.0f - std::exp(-1.4f * max_v * float(i) / size);
      const float v = float(i) / size;
      const float e = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
      srgb[i] = std::uint8_t(std::lround(std::clamp(e, 0.0f, 1.0f) * 255.0f));
    }
  }
};
const ToneTable& tone_table() {
  static const ToneTable table;
  return table;
}

}  // namespace

cv::Mat kinect_depth(const cv::Mat& clean, const cv::Mat& incidence_cos, const cv::Mat& dropout, float fx,
                     std::uint64_t seed, const KinectModel& m) {
  const int w = clean.cols, h = clean.rows;
  cv::Mat out(h, w, CV_32FC1, cv::Scalar(0));
  const float fb = fx * m.baseline;               // disparity (pixels) times depth at this resolution
  const float fb8_640 = 8.0f * fb * (640.0f / float(w));  // in 1/8 pixel at the sensor's 640 columns
  const int subsamples = std::clamp(static_cast<int>(std::lround(640.0 / w)), 1, 4);  // sensor pixels per pixel, per axis
  // Projector shadow: the projector sits beside the camera (+x); the point at x with depth d is
  // hidden from it when some nearer surface at x + s has fb (1/q - 1/d) >= s. With
  // reach(x) = max over s >= 1 of (fb / z[x + s] - s), that is reach(x) >= fb / d, and
  // reach(x) = max(fb / z[x + 1], reach(x + 1)) - 1 takes one pass from the right.
  std::vector<float> reach(static_cast<std::size_t>(w));
  // Clustered holes (failed pattern matches come in patches): bilinear noise on a 16-pixel lattice
  // at 640 columns, dropped above the threshold that loses blob_dropout of the image.
  const float cell = 16.0f * float(w) / 640.0f;
  // Quantile of the bilinear noise for a wanted fraction f (fitted to a Monte Carlo run: within
  // 10 % of f for f in 0.01..0.08).
  const float blob_threshold = 1.0f - 0.72f * std::pow(std::max(m.blob_dropout, 1e-6f), 0.45f);
  auto blob = [&](int x, int y) {
    const float gx = float(x) / cell, gy = float(y) / cell;
    const int ix = int(gx), iy = int(gy);
    const float tx = gx - float(ix), ty = gy - float(iy);
    auto at = [&](int a, int b) { return unit(hash(seed ^ 0xb10bull, std::uint64_t(a), std::uint64_t(b))); };
    const float top = at(ix, iy) + (at(ix + 1, iy) - at(ix, iy)) * tx;
    const float bottom = at(ix, iy + 1) + (at(ix + 1, iy + 1) - at(ix, iy + 1)) * tx;
    const float v = top + (bottom - top) * ty;
    return v;
  };
  // Unit-variance noise correlated over about `window` sensor pixels (a Kinect matches 9x9
  // windows), as normals on a lattice blended bilinearly and renormalised by the blend weights
  // so the variance stays 1. With it and the sensor-pixel averaging below, geometric edges
  // (segment/geometric_edges defaults) cover 43% of seed 5's first frame instead of 83%;
  // noise-free it is 7%, and a real 7-Scenes frame (100) at 320x240 shows 26%.
  constexpr int window = 12;
  auto correlated = [&](int sx, int sy) {
    const float gx = float(sx) / window, gy = float(sy) / window;
    const int ix = int(gx), iy = int(gy);
    const float tx = gx - float(ix), ty = gy - float(iy);
    const float w00 = (1 - tx) * (1 - ty), w10 = tx * (1 - ty), w01 = (1 - tx) * ty, w11 = tx * ty;
    auto g = [&](int a, int b) { return hashed_normal(seed ^ 0xc0ffeeull, std::uint64_t(b) * 100003u + std::uint64_t(a), 6); };
    const float v = w00 * g(ix, iy) + w10 * g(ix + 1, iy) + w01 * g(ix, iy + 1) + w11 * g(ix + 1, iy + 1);
    return v / std::sqrt(w00 * w00 + w10 * w10 + w01 * w01 + w11 * w11);
  };
  for (int y = 0; y < h; ++y) {
    const float* z = clean.ptr<float>(y);
    float r = -1e30f;
    for (int x = w - 1; x >= 0; --x) {
      reach[std::size_t(x)] = r;
      r = std::max(r, z[x] > 0.0f ? fb / z[x] : -1e30f) - 1.0f;
    }
    for (int x = 0; x < w; ++x) {
      const float d = z[x];
      const std::uint64_t px = std::uint64_t(y) * std::uint64_t(w) + std::uint64_t(x);
      if (!(d >= m.min_range && d <= m.max_range)) continue;
      if (unit(hash(seed, px, 1)) < dropout.at<float>(y, x)) continue;
      const float c = incidence_cos.at<float>(y, x);
      if (c < m.grazing_cos) continue;
      if (c < 2.0f * m.grazing_cos && unit(hash(seed, px, 2)) < 0.5f * (2.0f * m.grazing_cos - c) / m.grazing_cos) continue;
      if (unit(hash(seed, px, 3)) < m.speckle_dropout) continue;
      if (m.blob_dropout > 0.0f && blob(x, y) > blob_threshold) continue;
      if (reach[std::size_t(x)] >= fb / d) continue;  // projector shadow
      // Discontinuities: the correlation window straddles two surfaces. Most such pixels are
      // lost; of the rest, some take the other surface's depth (ragged edges).
      float jump = 0.0f, other = d;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        const float q = clean.at<float>(yy, xx);
        const float diff = q > 0.0f ? std::abs(q - d) : d;
        if (diff > jump) jump = diff, other = q > 0.0f ? q : d;
      }
      float surface = d;
      if (jump > 0.04f * d) {
        const float u = unit(hash(seed, px, 4));
        if (u < m.edge_dropout) continue;
        if (u < m.edge_dropout + 0.5f * (1.0f - m.edge_dropout)) surface = other;
      }
      // Axial noise, mostly correlated over the sensor's block-matching window (neighbouring
      // pixels share most of it), and disparity quantised at the sensor's 640 columns. Below that resolution each
      // pixel averages its sensor pixels (subsamples² of them), as a real 640x480 frame halved
      // by the frame sources does: without it, independent noise and 1/8-pixel disparity steps
      // at 320x240 make normals far rougher than a real Kinect's (geometric edges on most pixels).
      const float sigma = 0.0012f + 0.0019f * (surface - 0.4f) * (surface - 0.4f);
      float sum = 0.0f;
      for (int s = 0; s < subsamples * subsamples; ++s) {
        const int sx = x * subsamples + s % subsamples, sy = y * subsamples + s / subsamples;
        const std::uint64_t sensor_px = std::uint64_t(sy) * std::uint64_t(w * subsamples) + std::uint64_t(sx);
        const float n = 0.45f * hashed_normal(seed, sensor_px, 5) + 0.89f * correlated(sx, sy);
        float noisy = surface + sigma * n;
        if (m.quantise) {
          const float disparity = std::round(fb8_640 / noisy);
          noisy = disparity > 0.0f ? fb8_640 / disparity : 0.0f;
        }
        sum += noisy;
      }
      const float noisy = sum / float(subsamples * subsamples);
      out.at<float>(y, x) = noisy <= m.max_range ? noisy : 0.0f;
    }
  }
  return out;
}

cv::Mat camera_image(const cv::Mat& linear, std::uint64_t seed, double exposure, const CameraModel& m, bool noise) {
  cv::Mat img = linear;
  if (noise && m.blur_sigma > 0.0f) cv::GaussianBlur(linear, img, cv::Size(3, 3), m.blur_sigma, m.blur_sigma, cv::BORDER_REPLICATE);
  const int w = img.cols, h = img.rows;
  cv::Mat out(h, w, CV_8UC3);
  const float cx = 0.5f * float(w - 1), cy = 0.5f * float(h - 1), r2max = cx * cx + cy * cy;
  const ToneTable& t = tone_table();
  for (int y = 0; y < h; ++y) {
    const auto* in = img.ptr<cv::Vec3f>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      const float r2 = ((float(x) - cx) * (float(x) - cx) + (float(y) - cy) * (float(y) - cy)) / r2max;
      const float gain = float(exposure) * (noise ? 1.0f - m.vignetting * r2 : 1.0f);
      const std::uint64_t px = std::uint64_t(y) * std::uint64_t(w) + std::uint64_t(x);
      for (int c = 0; c < 3; ++c) {
        const float lin = std::clamp(in[x][c] * gain, 0.0f, ToneTable::max_v);
        float v = t.tone[std::size_t(lin * (ToneTable::size / ToneTable::max_v))];
        if (noise) v += (m.read_noise + m.shot_noise * std::sqrt(v)) * hashed_normal(seed, px, 10 + c);
        o[x][c] = t.srgb[std::size_t(std::clamp(v, 0.0f, 1.0f) * ToneTable::size)];
      }
    }
  }
  return out;
}

}  // namespace semap::io::synth
