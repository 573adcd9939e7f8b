// Synthetic sequences: a seeded room, a trajectory through it and the sensor models, as a live
// FrameSource (rendered on the fly) or written out as a TUM-layout folder with labels/, and the
// CNN's training set (many rooms and views, split by room).
#pragma once

#include "io/frame_source.hpp"
#include "io/synth_render.hpp"
#include "io/synth_trajectory.hpp"

#include <array>
#include <future>

namespace semap::io {

struct SynthOptions {
  std::uint64_t seed = 1;
  std::size_t frames = 300;
  int width = 320, height = 240;
  double fps = 30.0;
  synth::Motion motion = synth::Motion::handheld;
  synth::RoomOptions room;
  synth::RenderOptions render;
  unsigned threads = 0;  // 0: all hardware threads (results do not depend on it)
  bool prefetch = true;  // SyntheticSource renders the next frame in the background
};

// The Kinect-like camera at any resolution: 525 px focal length at 640x480.
Intrinsics synth_intrinsics(int width, int height);

class SyntheticSource : public FrameSource {
public:
  explicit SyntheticSource(SynthOptions synth, const SourceOptions& options = {});
  SyntheticSource(const SyntheticSource&) = delete;  // a background render holds `this`
  SyntheticSource& operator=(const SyntheticSource&) = delete;
  std::optional<Frame> next() override;
  const Intrinsics& intrinsics() const override { return intrinsics_; }
  std::optional<std::size_t> size() const override { return end_ - next_; }
  std::string description() const override;
  // Rendered from one camera: colour and depth share every pixel (unless the options say otherwise).
  bool depth_registered() const override { return depth_registered_; }

  const synth::Room& room() const { return room_; }
  Eigen::Isometry3d pose_at(std::size_t frame) const;
  // Renders frame i (independent of the iteration state).
  synth::RenderedFrame render_frame(std::size_t frame) const;
  Frame frame(std::size_t i) const;

private:
  SynthOptions synth_;
  synth::Room room_;
  synth::Trajectory trajectory_;
  Intrinsics intrinsics_;
  bool depth_registered_;
  std::size_t next_ = 0, end_ = 0;
  std::future<Frame> ahead_;  // frame next_, being rendered while the caller works on the last one
};

struct ClassCounts {
  std::array<std::uint64_t, 14> pixels{};
  std::uint64_t frames = 0;
  void add(const cv::Mat& labels);
  void add(const ClassCounts& other);
};

// rgb/NNNNNN.png, depth/NNNNNN.png (uint16, metres x 5000), labels/NNNNNN.png (class ids),
// rgb.txt, depth.txt, groundtruth.txt, camera.txt. Frames render in parallel; the bytes do not
// depend on the thread count.
ClassCounts write_sequence(const std::filesystem::path& dir, const SynthOptions& options);

struct TrainingSetOptions {
  std::uint64_t seed = 1;
  std::size_t rooms = 100, views = 20;
  double val_fraction = 0.1;  // of the rooms, at least one when there are two or more
  int width = 320, height = 240;
  synth::RoomOptions room;
  synth::RenderOptions render;
  unsigned threads = 0;
};
struct TrainingSetSummary {
  std::size_t train_rooms = 0, val_rooms = 0;
  ClassCounts train, val;
};
// DIR/train/room_NNNN/ and DIR/val/room_NNNN/ (TUM-layout folders of random views), DIR/dataset.json.
TrainingSetSummary write_training_set(const std::filesystem::path& dir, const TrainingSetOptions& options);

}  // namespace semap::io
