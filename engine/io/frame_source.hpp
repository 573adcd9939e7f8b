// Frame sources: every input (TUM / ICL-NUIM folders, NYU and SUN RGB-D frames, OpenNI2
// devices and .oni files, synthetic rooms) delivers the same Frame at the processing
// resolution, so the rest of the engine never sees a file format.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace semap::io {

// Pinhole intrinsics at the processing resolution (pixel centres at integer coordinates).
struct Intrinsics {
  float fx, fy, cx, cy;
  int width, height;
};

struct Frame {
  std::size_t index = 0;   // frame number in the source (after --start)
  // Seconds: the time the frame's geometry and pose refer to. Where colour and depth are stamped
  // apart (TUM lists, up to 20 ms on fr1), this is the depth's time (SourceOptions::pose_time),
  // since tracking and fusion use the depth; the colour's time is colour_timestamp.
  double timestamp = 0;
  double colour_timestamp = 0;
  cv::Mat rgb;             // CV_8UC3, RGB channel order, processing resolution
  cv::Mat depth;           // CV_32FC1 metres, 0 = invalid, same size
  std::optional<Eigen::Isometry3d> gt_pose;  // camera-to-world ground truth, when known
  cv::Mat labels;          // CV_8UC1 class ids 0..13 (DESIGN.md), empty if none
  std::string name;        // e.g. the rgb file name, for messages
};

class FrameSource {
public:
  virtual ~FrameSource() = default;
  virtual std::optional<Frame> next() = 0;  // nullopt at the end
  virtual const Intrinsics& intrinsics() const = 0;
  virtual std::optional<std::size_t> size() const = 0;  // frames left, when known
  virtual std::string description() const = 0;
  // Whether the depth image is registered to the colour image (pixel (u, v) of both sees the same
  // point): TUM, ICL-NUIM and the synthetic rooms yes, 7-Scenes and raw Kinect dumps no, an
  // OpenNI device when its depth-to-colour registration is on. Tracking uses the colour only where
  // it is (slam::SlamConfig::depth_registered); SourceOptions::depth_registered overrides it.
  virtual bool depth_registered() const = 0;
};

// Input that cannot be read: the message names the file and, where there is one, the frame.
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// How uint16 depth images encode metres.
enum class DepthEncoding {
  automatic,      // from the format (camera.txt depth_scale, SUN / NYU file conventions, else scaled)
  scaled,         // metres = value / depth_scale
  sun_rotated,    // SUN RGB-D: millimetres = (v >> 3) | (v << 13), 16 bits
  nyu_disparity,  // NYU Depth v2 raw dump: 11-bit Kinect disparity, little-endian PGM
};

struct SourceOptions {
  std::size_t start = 0;       // skip this many frames
  std::size_t max_frames = 0;  // 0 = all
  int width = 320, height = 240;  // processing resolution; the source must be an integer multiple
  DepthEncoding depth_encoding = DepthEncoding::automatic;
  double depth_scale = 0;      // units per metre for scaled depth; 0 = camera.txt, else 5000 (TUM)
  std::vector<std::uint16_t> invalid_depth = {0, 65535};  // raw codes meaning "no depth"
  std::string intrinsics_preset;  // "" = camera file in the folder, else guessed; or a preset name
  double max_time_difference = 0.02;  // s: colour/depth association tolerance (TUM associate.py)
  // Which of a colour/depth pair's times a frame (its pose, its ground truth) carries: the depth's
  // (the tracker estimates where the depth camera was) or the colour's.
  enum class PoseTime { depth, colour } pose_time = PoseTime::depth;
  double max_pose_gap = 0.1;   // s: no ground-truth pose further than this from a recorded one
  // Overrides what the source reports about its depth's registration to colour (FrameSource::
  // depth_registered): for a folder whose camera.txt and name do not say, or a device that lies.
  std::optional<bool> depth_registered;
  bool labels = true;          // read labels/ when present
  bool prefetch = true;        // file sources read the next frame in the background (same frames)
  // Non-fatal problems (all-zero depth, reordered timestamps, frames without a pose). Default:
  // one line on stderr.
  std::function<void(const std::string&)> on_warning;
};

// Detects the format of `path` (a TUM/ICL-NUIM folder, a tum-pairs style folder, an NYU raw dump
// or SUN RGB-D folder, a single colour image with its depth beside it, an .oni file, "openni" /
// "openni:URI" for a live device, "synth[:SEED]" for a generated room) and opens it.
std::unique_ptr<FrameSource> open_source(const std::filesystem::path& path, const SourceOptions& options);

// Named intrinsics at 640x480: kinect (525, 319.5, 239.5), freiburg1/2/3 (TUM), icl (ICL-NUIM),
// nyu (NYU v2 colour camera). Throws IoError naming the known presets for an unknown name.
Intrinsics intrinsics_preset(const std::string& name);
std::vector<std::string> intrinsics_preset_names();

// camera.txt: lines "key value" (width, height, fx, fy, cx, cy, depth_scale, depth_registered);
// '#' comments. depth_registered is 1 (depth registered to colour) or 0 (not).
struct CameraFile {
  Intrinsics intrinsics;
  std::optional<double> depth_scale;
  std::optional<bool> depth_registered;
};
// Every value is range-checked (the message names the file, line and range): width and height
// whole numbers in [1, 16384], fx and fy in [kMinFocal, kMaxFocal] pixels, cx in [-width, 2 width],
// cy in [-height, 2 height], depth_scale in [kMinDepthScale, kMaxDepthScale] units per metre; a
// repeated key is an error.
inline constexpr double kMinFocal = 1.0, kMaxFocal = 1e5;
inline constexpr double kMinDepthScale = 1e-3, kMaxDepthScale = 1e6;
CameraFile read_camera_file(const std::filesystem::path& file);
CameraFile parse_camera_file(std::string_view text, const std::string& file);
// A whole file as text; a folder, a missing file or one over max_bytes is an IoError naming it.
std::string read_text_file(const std::filesystem::path& file, std::size_t max_bytes = std::size_t{256} << 20);
void write_camera_file(const std::filesystem::path& file, const Intrinsics& k, double depth_scale,
                       const std::string& comment);

// Intrinsics of an image shrunk by an integer factor (pixel centres stay centres).
Intrinsics scale_intrinsics(const Intrinsics& k, int factor);

// Bring one raw frame to the processing resolution: colour by area averaging; depth per block
// from the valid pixels only, averaging those close to the block's median so that neither
// invalid pixels nor the far side of a discontinuity leak in; labels by block majority.
// Throws IoError when the size is not an integer multiple of the target.
int resample_factor(int width, int height, int target_width, int target_height, const std::string& what);
cv::Mat downsample_rgb(const cv::Mat& rgb, int factor);
cv::Mat downsample_depth(const cv::Mat& depth_m, int factor);
cv::Mat downsample_labels(const cv::Mat& labels, int factor);

// Depth decoding (uint16 image -> CV_32F metres, 0 invalid).
cv::Mat decode_scaled_depth(const cv::Mat& raw, double depth_scale, const std::vector<std::uint16_t>& invalid);
cv::Mat decode_sun_depth(const cv::Mat& raw);
cv::Mat decode_nyu_disparity(const cv::Mat& raw_disparity);  // raw already byte-swapped to host order
// Reads the NYU raw dump PGM (16-bit, little-endian despite the PGM header), host-order values.
cv::Mat read_nyu_pgm(const std::filesystem::path& file);

// Image readers with errors that name the file: colour as CV_8UC3 RGB, labels checked 0..13.
cv::Mat read_rgb(const std::filesystem::path& file, const std::string& frame);
cv::Mat read_depth_u16(const std::filesystem::path& file, const std::string& frame);
cv::Mat read_labels(const std::filesystem::path& file, const std::string& frame);
// The same from a file's bytes (`what` names it in messages). A PNG declaring a side over 16384
// pixels is refused before decoding; so is any decoded image with a larger side.
cv::Mat decode_rgb(std::span<const std::uint8_t> bytes, const std::string& what);
cv::Mat decode_depth_u16(std::span<const std::uint8_t> bytes, const std::string& what);
cv::Mat decode_labels(std::span<const std::uint8_t> bytes, const std::string& what);

// Calls options.on_warning, or prints "semap: warning: ..." on stderr.
void warn(const SourceOptions& options, const std::string& message);

}  // namespace semap::io
