// TUM RGB-D / ICL-NUIM (TUM layout) folders: rgb.txt, depth.txt, groundtruth.txt, optional
// camera.txt and labels/. Colour and depth are associated by nearest timestamp as the TUM
// tools' associate.py does; a frame carries the depth's timestamp (SourceOptions::pose_time: the
// tracker estimates where the depth camera was) and its ground truth is interpolated at that time.
#pragma once

#include "io/file_list_source.hpp"
#include "io/frame_source.hpp"

#include <string_view>

namespace semap::io {

struct StampedPath {
  double timestamp;
  std::string path;
};
struct StampedPose {
  double timestamp;
  Eigen::Isometry3d pose;  // camera-to-world
};

// "timestamp path" lines ('#' comments, commas and tabs as separators). Out-of-order lines are
// sorted with a warning naming the file and line.
std::vector<StampedPath> read_tum_list(const std::filesystem::path& file, const SourceOptions& options);
// "timestamp tx ty tz qx qy qz qw" lines, sorted the same way.
std::vector<StampedPose> read_tum_trajectory(const std::filesystem::path& file, const SourceOptions& options);
// The same from a file's text (`file` names it in messages). Timestamps must be finite and within
// ±1e10 s, translations within ±1e4 m, quaternions of unit length (base/checks.hpp); repeated
// timestamps are warned about.
std::vector<StampedPath> parse_tum_list(std::string_view text, const std::string& file, const SourceOptions& options);
std::vector<StampedPose> parse_tum_trajectory(std::string_view text, const std::string& file,
                                              const SourceOptions& options);
void write_tum_trajectory(const std::filesystem::path& file, const std::vector<StampedPose>& poses);

// associate.py: every pair closer than max_difference is a candidate; candidates are taken in
// order of increasing |a - (b + offset)|, each stamp used at most once; the result is sorted by a.
// Returns index pairs into a and b (both sorted by time).
std::vector<std::pair<std::size_t, std::size_t>> associate(const std::vector<double>& a, const std::vector<double>& b,
                                                           double max_difference, double offset = 0.0);

// Pose at time t: linear in translation, slerp in rotation between the two recorded poses around
// t when they are at most max_gap apart; otherwise the nearest pose when it is within
// `tolerance`; otherwise none. `poses` sorted by time.
std::optional<Eigen::Isometry3d> interpolate_pose(const std::vector<StampedPose>& poses, double t, double max_gap,
                                                  double tolerance);

// What open_tum_folder reads from a TUM folder: the associated frames (times, files, ground
// truth) and the camera at the files' size (camera.txt, else the preset the folder's name implies).
struct TumFolderContents {
  std::vector<FrameRecord> records;
  Intrinsics camera;
  double depth_scale = 5000.0;
  std::string description;
  // camera.txt's depth_registered, else by the folder's name (7-Scenes: no; TUM, ICL-NUIM: yes),
  // unless SourceOptions::depth_registered says.
  bool depth_registered = true;
};
TumFolderContents read_tum_folder(const std::filesystem::path& dir, const SourceOptions& options);
std::unique_ptr<FrameSource> open_tum_folder(const std::filesystem::path& dir, const SourceOptions& options);
// A tum-pairs style folder: img_prev/img_curr.png, dep_prev/dep_curr.png, pose_prev/pose_curr.txt.
std::unique_ptr<FrameSource> open_image_pair_folder(const std::filesystem::path& dir, const SourceOptions& options);

}  // namespace semap::io
