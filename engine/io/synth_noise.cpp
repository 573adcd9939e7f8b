#include "io/synth_noise.hpp"

#include "io/synth_random.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace semap::io::synth {

namespace {

// Standard normal from a counter: the same pixel and seed always give the same value.
float hashed_normal(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  const std::uint64_t h = hash(seed, a, b);
  const float u1 = 1.0f - unit(h), u2 = unit(mix64(h));
  return std::sqrt(-2.0f * std::log(u1)) * std::cos(6.2831853f * u2);
}

}  // namespace

cv::Mat kinect_depth(const cv::Mat& clean, const cv::Mat& incidence_cos, const cv::Mat& dropout, float fx,
                     std::uint64_t seed, const KinectModel& m) {
  const int w = clean.cols, h = clean.rows;
  cv::Mat out(h, w, CV_32FC1, cv::Scalar(0));
  const float fb = fx * m.baseline;               // disparity (pixels) times depth at this resolution
  const float fb8_640 = 8.0f * fb * (640.0f / float(w));  // in 1/8 pixel at the sensor's 640 columns
  const int max_shift = int(std::ceil(fb * (1.0f / m.min_range)));
  for (int y = 0; y < h; ++y) {
    const float* z = clean.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const float d = z[x];
      const std::uint64_t px = std::uint64_t(y) * std::uint64_t(w) + std::uint64_t(x);
      if (!(d >= m.min_range && d <= m.max_range)) continue;
      if (unit(hash(seed, px, 1)) < dropout.at<float>(y, x)) continue;
      const float c = incidence_cos.at<float>(y, x);
      if (c < m.grazing_cos) continue;
      if (c < 2.0f * m.grazing_cos && unit(hash(seed, px, 2)) < 0.5f * (2.0f * m.grazing_cos - c) / m.grazing_cos) continue;
      if (unit(hash(seed, px, 3)) < m.speckle_dropout) continue;
      // Projector shadow: the projector sits beside the camera (+x); a nearer surface up to the
      // parallax shift to the right hides this point from it.
      bool shadow = false;
      for (int s = 1; s <= max_shift && x + s < w && !shadow; ++s) {
        const float q = z[x + s];
        if (q > 0.0f && q < d - 0.01f && fb * (1.0f / q - 1.0f / d) >= float(s)) shadow = true;
      }
      if (shadow) continue;
      // Discontinuities: the correlation window straddles two surfaces.
      float jump = 0.0f;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        const float q = clean.at<float>(yy, xx);
        jump = std::max(jump, q > 0.0f ? std::abs(q - d) : d);
      }
      if (jump > 0.04f * d && unit(hash(seed, px, 4)) < m.edge_dropout) continue;
      // Axial noise, partly correlated over 2x2 blocks as the sensor's matching window is.
      const float sigma = 0.0012f + 0.0019f * (d - 0.4f) * (d - 0.4f);
      const float n = 0.8f * hashed_normal(seed, px, 5) +
                      0.6f * hashed_normal(seed, std::uint64_t(y / 2) * 100003u + std::uint64_t(x / 2), 6);
      float noisy = d + sigma * n;
      if (m.quantise) {
        const float disparity = std::round(fb8_640 / noisy);
        noisy = disparity > 0.0f ? fb8_640 / disparity : 0.0f;
      }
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
  for (int y = 0; y < h; ++y) {
    const auto* in = img.ptr<cv::Vec3f>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < w; ++x) {
      const float r2 = ((float(x) - cx) * (float(x) - cx) + (float(y) - cy) * (float(y) - cy)) / r2max;
      const float gain = float(exposure) * (noise ? 1.0f - m.vignetting * r2 : 1.0f);
      const std::uint64_t px = std::uint64_t(y) * std::uint64_t(w) + std::uint64_t(x);
      for (int c = 0; c < 3; ++c) {
        float v = in[x][c] * gain;
        v = 1.0f - std::exp(-1.4f * v);  // soft shoulder instead of hard clipping
        if (noise) v += (m.read_noise + m.shot_noise * std::sqrt(std::max(v, 0.0f))) * hashed_normal(seed, px, 10 + c);
        v = std::clamp(v, 0.0f, 1.0f);
        const float srgb = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
        o[x][c] = std::uint8_t(std::lround(srgb * 255.0f));
      }
    }
  }
  return out;
}

}  // namespace semap::io::synth
