// The machinery every file-based source shares: a list of frame records (files, time, pose),
// start/limit, image checks, depth decoding, and bringing frames to the processing resolution.
#pragma once

#include "io/frame_source.hpp"

namespace semap::io {

struct FrameRecord {
  double timestamp = 0;         // the frame's (pose) time, Frame::timestamp
  double colour_timestamp = 0;  // Frame::colour_timestamp
  std::filesystem::path rgb, depth;
  std::optional<std::filesystem::path> labels;
  std::optional<Eigen::Isometry3d> gt_pose;
};

class FileListSource : public FrameSource {
public:
  // `native`: intrinsics of the files (their full size). `depth_scale` applies to scaled depth.
  // `depth_registered`: what the format says (SourceOptions::depth_registered overrides it).
  FileListSource(std::vector<FrameRecord> records, Intrinsics native, DepthEncoding encoding, double depth_scale,
                 SourceOptions options, std::string description, bool depth_registered);

  std::optional<Frame> next() override;
  // Random access to record `index` (0 = the first record, before `start`), as next() reads it.
  Frame read(std::size_t index) const;
  std::size_t records() const { return records_.size(); }
  const Intrinsics& intrinsics() const override { return intrinsics_; }
  std::optional<std::size_t> size() const override { return end_ - next_; }
  std::string description() const override { return description_; }
  bool depth_registered() const override { return depth_registered_; }

private:
  std::vector<FrameRecord> records_;
  Intrinsics native_, intrinsics_;
  DepthEncoding encoding_;
  double depth_scale_;
  SourceOptions options_;
  std::string description_;
  bool depth_registered_;
  int factor_ = 1;
  std::size_t next_ = 0, end_ = 0;
};

}  // namespace semap::io
