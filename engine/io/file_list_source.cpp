#include "io/file_list_source.hpp"

#include <opencv2/core.hpp>

namespace semap::io {

FileListSource::FileListSource(std::vector<FrameRecord> records, Intrinsics native, DepthEncoding encoding,
                               double depth_scale, SourceOptions options, std::string description,
                               bool depth_registered)
    : records_(std::move(records)), native_(native), encoding_(encoding), depth_scale_(depth_scale),
      options_(std::move(options)), description_(std::move(description)),
      depth_registered_(options_.depth_registered.value_or(depth_registered)) {
  factor_ = resample_factor(native_.width, native_.height, options_.width, options_.height, description_);
  intrinsics_ = scale_intrinsics(native_, factor_);
  next_ = std::min(options_.start, records_.size());
  end_ = options_.max_frames == 0 ? records_.size() : std::min(records_.size(), next_ + options_.max_frames);
}

std::optional<Frame> FileListSource::next() {
  if (next_ >= end_) return std::nullopt;
  return read(next_++);
}

Frame FileListSource::read(std::size_t index) const {
  const FrameRecord& r = records_.at(index);
  const std::string frame = "frame " + std::to_string(index);

  Frame f;
  f.index = index;
  f.timestamp = r.timestamp;
  f.colour_timestamp = r.colour_timestamp;
  f.name = r.rgb.filename().string();
  f.gt_pose = r.gt_pose;
  cv::Mat rgb = read_rgb(r.rgb, frame);
  cv::Mat depth;
  switch (encoding_) {
    case DepthEncoding::nyu_disparity: depth = decode_nyu_disparity(read_nyu_pgm(r.depth)); break;
    case DepthEncoding::sun_rotated: depth = decode_sun_depth(read_depth_u16(r.depth, frame)); break;
    default: depth = decode_scaled_depth(read_depth_u16(r.depth, frame), depth_scale_, options_.invalid_depth); break;
  }
  const auto size_text = [](const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); };
  if (rgb.cols != native_.width || rgb.rows != native_.height)
    throw IoError(r.rgb.string() + " (" + frame + "): colour image is " + size_text(rgb) + ", the camera is " +
                  std::to_string(native_.width) + "x" + std::to_string(native_.height));
  if (depth.size() != rgb.size())
    throw IoError(r.depth.string() + " (" + frame + "): depth image is " + size_text(depth) + ", colour is " +
                  size_text(rgb));
  if (cv::countNonZero(depth) == 0) warn(options_, r.depth.string() + " (" + frame + "): depth has no valid pixel");
  cv::Mat labels;
  if (r.labels) {
    if (std::filesystem::exists(*r.labels)) {
      labels = read_labels(*r.labels, frame);
      if (labels.size() != rgb.size())
        throw IoError(r.labels->string() + " (" + frame + "): label image is " + size_text(labels) + ", colour is " +
                      size_text(rgb));
    } else {
      warn(options_, r.labels->string() + " (" + frame + "): no label image for this frame");
    }
  }
  f.rgb = downsample_rgb(rgb, factor_);
  f.depth = downsample_depth(depth, factor_);
  f.labels = downsample_labels(labels, factor_);
  return f;
}

}  // namespace semap::io
