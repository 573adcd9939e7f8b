// libFuzzer target: any bytes as a colour, depth and label image (PNG or whatever OpenCV
// decodes), then brought to half size as the frame sources do.
#include "io/frame_source.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // OpenCV's own cap on decoded pixels is set to 2048² by tests/fuzz/run_fuzz.cmake (it is read
  // when OpenCV loads, before this runs); semap's limit, 16384², is tested by tests/io.
  const std::span<const std::uint8_t> bytes(data, size);
  using semap::io::IoError;
  try {
    const cv::Mat rgb = semap::io::decode_rgb(bytes, "rgb.png");
    if (rgb.cols % 2 == 0 && rgb.rows % 2 == 0) (void)semap::io::downsample_rgb(rgb, 2);
  } catch (const IoError&) {
  }
  try {
    const cv::Mat raw = semap::io::decode_depth_u16(bytes, "depth.png");
    const cv::Mat depth = semap::io::decode_scaled_depth(raw, 5000.0, {0, 65535});
    if (depth.cols % 2 == 0 && depth.rows % 2 == 0) (void)semap::io::downsample_depth(depth, 2);
  } catch (const IoError&) {
  }
  try {
    const cv::Mat labels = semap::io::decode_labels(bytes, "labels.png");
    if (labels.cols % 2 == 0 && labels.rows % 2 == 0) (void)semap::io::downsample_labels(labels, 2);
  } catch (const IoError&) {
  }
  return 0;
}
