// Frame sequences for the SLAM benchmark: TUM-layout folders read through engine/io (the
// 7-Scenes sample and TUM fr1/rpy in ../shared/data) and a
// synthetic handheld sequence through the analytic test scene with a Kinect-like noise model,
// and the project's own synthetic rooms (engine/io synth).
#pragma once

#include "base/image_size.hpp"

#include <Eigen/Geometry>
#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace semap::bench {

struct BenchFrame {
  double timestamp = 0;
  std::vector<float> depth;            // metres at the working size
  std::vector<std::uint32_t> rgba;     // RGBA8
  std::vector<std::uint8_t> rgb;       // the same colour as RGB bytes (for Open3D)
  std::optional<Eigen::Isometry3d> gt; // camera-to-world
};

// How the sequences are read: settings for exploring a sequence's calibration and noise, all off
// by default (the published figures use the defaults).
struct SequenceOptions {
  bool full_res = false;     // TUM layout: track and fuse at the recorded size instead of 320x240
  std::size_t start = 0;     // TUM layout: skip this many frames
  std::string intrinsics_preset;  // TUM layout: a preset instead of camera.txt / the folder name
  bool colour_time = false;  // TUM layout: frames (and their ground truth) at the colour's time, not the depth's
  double gt_offset_s = 0;    // TUM layout: ground truth taken at the frame's time plus this (a sync probe)
  double focal_scale = 1.0;  // TUM layout: multiplies the focal lengths
  double depth_scale = 1.0;  // TUM layout: multiplies the depths
  bool noise = true;         // synthetic handheld: the depth noise and dropouts below
  double synthetic_speed = 1.0;      // synthetic handheld: the motion this many times faster
  double synthetic_readout_s = 0.0;  // synthetic handheld: a rolling shutter of this readout (0: global)
  std::optional<bool> depth_registered;  // overrides what a sequence says (Sequence::depth_registered)
};

class Sequence {
public:
  virtual ~Sequence() = default;
  virtual std::size_t size() const = 0;
  virtual BenchFrame frame(std::size_t i) const = 0;
  ImageSize image_size{320, 240};
  glm::vec4 intrinsics{};
  std::string name;
  bool depth_registered = true;  // io::FrameSource::depth_registered (7-Scenes: no)
};

// TUM layout at `dir`, resampled to 320×240 (depth as engine/io halves it, colour area), first `max_frames`.
std::unique_ptr<Sequence> open_tum_layout(const std::filesystem::path& dir, std::size_t max_frames,
                                          const SequenceOptions& options = {});
// Analytic room, handheld-like motion, axial noise σ(z) = 0.0012 + 0.0019 (z - 0.4)² and 2% dropouts.
std::unique_ptr<Sequence> synthetic_handheld(std::size_t frames, const SequenceOptions& options = {},
                                             std::uint32_t seed = 1);

// A project synthetic room (engine/io synth, seed `seed`) with its Kinect-like noise model.
std::unique_ptr<Sequence> synthetic_room(std::size_t frames, std::uint64_t seed);

}  // namespace semap::bench
