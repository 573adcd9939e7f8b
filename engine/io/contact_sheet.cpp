#include "io/contact_sheet.hpp"

#include "base/classes.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace semap::io {

cv::Mat colourise_depth(const cv::Mat& depth_m, float max_depth) {
  cv::Mat scaled(depth_m.size(), CV_8UC1);
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x)
      scaled.at<std::uint8_t>(y, x) = std::uint8_t(std::clamp(depth_m.at<float>(y, x) / max_depth * 255.0f, 0.0f, 255.0f));
  cv::Mat bgr, rgb;
  cv::applyColorMap(scaled, bgr, cv::COLORMAP_TURBO);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  rgb.setTo(cv::Scalar(0, 0, 0), depth_m <= 0.0f);
  return rgb;
}

cv::Mat colourise_labels(const cv::Mat& labels) {
  cv::Mat rgb(labels.size(), CV_8UC3);
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const auto c = class_colours[std::min<std::size_t>(labels.at<std::uint8_t>(y, x), class_count - 1)];
      rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(c.r, c.g, c.b);
    }
  return rgb;
}

cv::Mat contact_sheet(const std::vector<Frame>& frames, const std::string& title) {
  if (frames.empty()) return {};
  const bool labels = std::any_of(frames.begin(), frames.end(), [](const Frame& f) { return !f.labels.empty(); });
  const int w = frames[0].rgb.cols, h = frames[0].rgb.rows, columns = labels ? 3 : 2, gap = 4, header = 28;
  const int legend = labels ? 22 : 0;
  cv::Mat sheet(header + legend + int(frames.size()) * (h + gap), columns * (w + gap) - gap, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(sheet, title, {4, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (labels) {  // palette legend
    int x = 4;
    for (int c = 1; c < class_count; ++c) {
      const auto col = class_colours[std::size_t(c)];
      const std::string name(class_names[std::size_t(c)]);
      cv::rectangle(sheet, cv::Rect(x, header + 4, 12, 12), cv::Scalar(col.r, col.g, col.b), cv::FILLED);
      cv::putText(sheet, name, {x + 14, header + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      x += 18 + int(name.size()) * 7;
    }
  }
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    const int y = header + legend + int(i) * (h + gap);
    f.rgb.copyTo(sheet(cv::Rect(0, y, w, h)));
    colourise_depth(f.depth).copyTo(sheet(cv::Rect(w + gap, y, w, h)));
    if (labels && !f.labels.empty()) colourise_labels(f.labels).copyTo(sheet(cv::Rect(2 * (w + gap), y, w, h)));
    cv::putText(sheet, f.name, {4, y + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return sheet;
}

std::vector<Frame> sample_frames(FrameSource& source, std::size_t count, std::size_t stride) {
  std::vector<Frame> out;
  std::size_t i = 0;
  while (out.size() < count) {
    auto f = source.next();
    if (!f) break;
    if (i++ % std::max<std::size_t>(stride, 1) == 0) out.push_back(std::move(*f));
  }
  return out;
}

void write_rgb_png(const std::filesystem::path& file, const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(file.string(), bgr)) throw IoError(file.string() + ": cannot write");
}

}  // namespace semap::io
