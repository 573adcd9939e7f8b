#include "export/picture.hpp"

#include "base/classes.hpp"
#include "export/image.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

namespace semap::exporter {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Mat as_mat(const RgbImage& image) {
  if (image.rgb.size() != std::size_t(image.width) * image.height * 3)
    throw std::invalid_argument("picture: " + std::to_string(image.rgb.size()) + " bytes for " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) + " RGB");
  return cv::Mat(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data())).clone();
}

RgbImage from_mat(const cv::Mat& m) {
  RgbImage out{m.cols, m.rows, {}};
  out.rgb.assign(m.datastart, m.dataend);
  return out;
}

// Text scale for a picture of this width: readable at 320 px, not huge at 1920.
double text_scale(int width) { return std::clamp(width / 1400.0, 0.45, 0.7); }

}  // namespace

RgbImage with_class_legend(const RgbImage& picture) {
  const cv::Mat top = as_mat(picture);
  const double scale = text_scale(picture.width);
  int baseline = 0;
  int widest = 0;
  for (int c = 1; c < class_count; ++c)
    widest = std::max(widest, cv::getTextSize(std::string(class_names[c]), kFont, scale, 1, &baseline).width);
  const int row_h = int(28 * scale / 0.5), swatch = row_h * 3 / 5, pad = row_h / 3;
  const int entry_w = swatch + pad + widest + 2 * pad;
  const int fit = std::max(1, (picture.width - pad) / entry_w);
  const int rows = (class_count - 1 + fit - 1) / fit;
  const int per_row = (class_count - 1 + rows - 1) / rows;  // rows as even as they can be
  cv::Mat band(rows * row_h + pad, picture.width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int c = 1; c < class_count; ++c) {
    const int i = c - 1, x = pad + (i % per_row) * entry_w, y = pad + (i / per_row) * row_h;
    const Rgb8 colour = class_colours[std::size_t(c)];
    cv::rectangle(band, {x, y, swatch, swatch}, cv::Scalar(colour.r, colour.g, colour.b), cv::FILLED);
    cv::rectangle(band, {x, y, swatch, swatch}, cv::Scalar(0, 0, 0), 1);
    cv::putText(band, std::string(class_names[c]), {x + swatch + pad, y + swatch - 2}, kFont, scale,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::Mat out;
  cv::vconcat(top, band, out);
  return from_mat(out);
}

RgbImage side_by_side(std::span<const Panel> panels) {
  if (panels.empty()) throw std::invalid_argument("side_by_side: no panels");
  const int h = panels.front().image.height;
  int total_w = 0;
  for (const auto& p : panels) {
    if (p.image.height != h) throw std::invalid_argument("side_by_side: panels of different heights");
    total_w += p.image.width;
  }
  const double scale = text_scale(total_w / int(panels.size()) * 2);
  const int bar = int(30 * scale / 0.5);
  cv::Mat out(h + bar, total_w, CV_8UC3, cv::Scalar(255, 255, 255));
  int x = 0;
  for (const auto& p : panels) {
    as_mat(p.image).copyTo(out(cv::Rect(x, bar, p.image.width, h)));
    cv::putText(out, p.title, {x + 8, bar * 3 / 4}, kFont, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    x += p.image.width;
  }
  return from_mat(out);
}

RgbImage enlarged(const RgbImage& image, int factor) {
  if (factor < 1) throw std::invalid_argument("enlarged: factor " + std::to_string(factor));
  if (factor == 1) return image;
  cv::Mat big;
  cv::resize(as_mat(image), big, {}, factor, factor, cv::INTER_NEAREST);
  return from_mat(big);
}

void write_rgb_png(const std::filesystem::path& file, const RgbImage& image) {
  write_rgb_png(file, image.rgb, image.width, image.height);
}

}  // namespace semap::exporter
