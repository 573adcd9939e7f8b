// Contact sheets: one row per frame with its colour, colour-mapped depth and labels in the
// DESIGN.md palette, for looking at what a source delivers.
#pragma once

#include "io/frame_source.hpp"

namespace semap::io {

cv::Mat colourise_depth(const cv::Mat& depth_m, float max_depth = 5.0f);  // CV_8UC3 RGB, invalid black
cv::Mat colourise_labels(const cv::Mat& labels);                          // CV_8UC3 RGB, palette
// Rows of [rgb | depth | labels] (labels column only when some frame has labels), RGB order.
cv::Mat contact_sheet(const std::vector<Frame>& frames, const std::string& title);
// Takes `count` frames spread evenly over the source (`stride` frames apart).
std::vector<Frame> sample_frames(FrameSource& source, std::size_t count, std::size_t stride);
// Writes an RGB image as PNG (converting to OpenCV's BGR order).
void write_rgb_png(const std::filesystem::path& file, const cv::Mat& rgb);

}  // namespace semap::io
