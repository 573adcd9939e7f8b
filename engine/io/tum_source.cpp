#include "io/tum_source.hpp"

#include "base/checks.hpp"
#include "io/file_list_source.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace semap::io {

namespace {

namespace fs = std::filesystem;

// Non-comment lines with commas and tabs turned into spaces, with their line numbers.
std::vector<std::pair<int, std::string>> data_lines(std::string_view text) {
  std::vector<std::pair<int, std::string>> lines;
  int n = 0;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string line(text.substr(at, end - at));
    at = end + 1;
    ++n;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::replace(line.begin(), line.end(), '\t', ' ');
    const auto first = line.find_first_not_of(" \r");
    if (first == std::string::npos || line[first] == '#') continue;
    lines.emplace_back(n, std::move(line));
  }
  return lines;
}

// Sorts by time (with a warning naming the first out-of-order line) and warns once about
// timestamps that repeat an earlier one: association uses each stamp once, so such frames are
// dropped, and a repeated ground-truth stamp gives no interpolation.
template <typename T>
void sort_by_time(std::vector<T>& items, const std::vector<int>& line_numbers, const std::string& file,
                  const SourceOptions& options) {
  for (std::size_t i = 1; i < items.size(); ++i)
    if (items[i].timestamp < items[i - 1].timestamp) {
      warn(options, file + ":" + std::to_string(line_numbers[i]) + ": timestamp " +
                        std::to_string(items[i].timestamp) + " is earlier than the line before; sorting by time");
      std::vector<std::size_t> order(items.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return items[a].timestamp < items[b].timestamp; });
      std::vector<T> sorted;
      std::vector<int> numbers;
      for (const auto k : order) {
        sorted.push_back(std::move(items[k]));
        numbers.push_back(line_numbers[k]);
      }
      items = std::move(sorted);
      return sort_by_time(items, numbers, file, options);
    }
  std::size_t repeats = 0, first = 0;
  for (std::size_t i = 1; i < items.size(); ++i)
    if (items[i].timestamp == items[i - 1].timestamp && repeats++ == 0) first = i;
  if (repeats > 0)
    warn(options, file + ":" + std::to_string(line_numbers[first]) + ": " + std::to_string(repeats) + " of " +
                      std::to_string(items.size()) + " timestamps repeat an earlier one (first: " +
                      number_text(items[first].timestamp) +
                      " s); each stamp is associated once, so the repeated lines are not used as frames or poses");
}

}  // namespace

std::vector<StampedPath> parse_tum_list(std::string_view text, const std::string& file, const SourceOptions& options) {
  std::vector<StampedPath> out;
  std::vector<int> numbers;
  for (const auto& [n, line] : data_lines(text)) {
    std::istringstream ls(line);
    StampedPath s{};
    if (!(ls >> s.timestamp >> s.path))
      throw IoError(file + ":" + std::to_string(n) + ": expected 'timestamp path', got '" + clip(line) + "'");
    check_timestamp<IoError>(s.timestamp, file, n);
    out.push_back(std::move(s));
    numbers.push_back(n);
  }
  sort_by_time(out, numbers, file, options);
  return out;
}

std::vector<StampedPath> read_tum_list(const fs::path& file, const SourceOptions& options) {
  return parse_tum_list(read_text_file(file), file.string(), options);
}

std::vector<StampedPose> parse_tum_trajectory(std::string_view text, const std::string& file,
                                              const SourceOptions& options) {
  std::vector<StampedPose> out;
  std::vector<int> numbers;
  for (const auto& [n, line] : data_lines(text)) {
    std::istringstream ls(line);
    double t, tx, ty, tz, qx, qy, qz, qw;
    if (!(ls >> t >> tx >> ty >> tz >> qx >> qy >> qz >> qw))
      throw IoError(file + ":" + std::to_string(n) + ": expected 'timestamp tx ty tz qx qy qz qw', got '" + clip(line) +
                    "'");
    check_timestamp<IoError>(t, file, n);
    check_translation<IoError>(tx, ty, tz, file, n);
    check_quaternion<IoError>(qx, qy, qz, qw, file, n);
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(tx, ty, tz);
    out.push_back({t, pose});
    numbers.push_back(n);
  }
  sort_by_time(out, numbers, file, options);
  return out;
}

std::vector<StampedPose> read_tum_trajectory(const fs::path& file, const SourceOptions& options) {
  return parse_tum_trajectory(read_text_file(file), file.string(), options);
}

void write_tum_trajectory(const fs::path& file, const std::vector<StampedPose>& poses) {
  std::ofstream out(file);
  if (!out) throw IoError(file.string() + ": cannot write");
  out << "# timestamp tx ty tz qx qy qz qw (camera-to-world)\n";
  char buf[256];
  for (const auto& p : poses) {
    Eigen::Quaterniond q(p.pose.linear());
    if (q.w() < 0) q.coeffs() *= -1.0;
    const Eigen::Vector3d t = p.pose.translation();
    std::snprintf(buf, sizeof buf, "%.6f %.7f %.7f %.7f %.7f %.7f %.7f %.7f\n", p.timestamp, t.x(), t.y(), t.z(), q.x(),
                  q.y(), q.z(), q.w());
    out << buf;
  }
  out.close();
  if (!out) throw IoError(file.string() + ": error writing (disk full?)");
}

std::vector<std::pair<std::size_t, std::size_t>> associate(const std::vector<double>& a, const std::vector<double>& b,
                                                           double max_difference, double offset) {
  struct Candidate {
    double diff;
    std::size_t i, j;
  };
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // b is sorted: only stamps within the window around a[i] - offset can match.
    auto j = std::size_t(std::lower_bound(b.begin(), b.end(), a[i] - offset - max_difference) - b.begin());
    for (; j < b.size() && b[j] + offset - a[i] < max_difference; ++j) {
      const double diff = std::abs(a[i] - (b[j] + offset));
      if (diff < max_difference) candidates.push_back({diff, i, j});
    }
  }
  // Python sorts the (diff, a, b) tuples: ties by a's stamp, then b's.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.diff != y.diff ? x.diff < y.diff : x.i != y.i ? x.i < y.i : x.j < y.j;
  });
  std::vector<char> used_a(a.size(), 0), used_b(b.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& c : candidates)
    if (!used_a[c.i] && !used_b[c.j]) {
      used_a[c.i] = used_b[c.j] = 1;
      matches.emplace_back(c.i, c.j);
    }
  std::sort(matches.begin(), matches.end());
  return matches;
}

std::optional<Eigen::Isometry3d> interpolate_pose(const std::vector<StampedPose>& poses, double t, double max_gap,
                                                  double tolerance) {
  if (poses.empty()) return std::nullopt;
  const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                      [](const StampedPose& p, double x) { return p.timestamp < x; });
  if (after != poses.end() && after->timestamp == t) return after->pose;
  if (after != poses.begin() && after != poses.end()) {
    const StampedPose& p0 = *(after - 1);
    const StampedPose& p1 = *after;
    if (p1.timestamp - p0.timestamp <= max_gap) {
      const double s = (t - p0.timestamp) / (p1.timestamp - p0.timestamp);
      const Eigen::Quaterniond q0(p0.pose.linear()), q1(p1.pose.linear());
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = q0.slerp(s, q1).normalized().toRotationMatrix();
      pose.translation() = (1.0 - s) * p0.pose.translation() + s * p1.pose.translation();
      return pose;
    }
  }
  const StampedPose* nearest = nullptr;
  if (after != poses.end()) nearest = &*after;
  if (after != poses.begin() && (!nearest || t - (after - 1)->timestamp < nearest->timestamp - t)) nearest = &*(after - 1);
  if (nearest && std::abs(nearest->timestamp - t) <= tolerance) return nearest->pose;
  return std::nullopt;
}

namespace {

struct Camera {
  Intrinsics k;
  double depth_scale;
  bool depth_registered;
};

// The folder's own name (not its parents'), lower case.
std::string folder_name(const fs::path& dir) {
  fs::path own = fs::absolute(dir).lexically_normal();
  if (own.filename().empty()) own = own.parent_path();  // "dir/" names dir
  std::string name = own.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return name;
}

Camera folder_camera(const fs::path& dir, const SourceOptions& options) {
  std::optional<double> file_scale;
  std::optional<bool> file_registered;
  Intrinsics k{};
  const std::string name = folder_name(dir);
  if (!options.intrinsics_preset.empty()) {
    k = intrinsics_preset(options.intrinsics_preset);
    if (fs::exists(dir / "camera.txt")) {
      const CameraFile cam = read_camera_file(dir / "camera.txt");
      file_scale = cam.depth_scale;
      file_registered = cam.depth_registered;
    }
  } else if (fs::exists(dir / "camera.txt")) {
    const CameraFile cam = read_camera_file(dir / "camera.txt");
    k = cam.intrinsics;
    file_scale = cam.depth_scale;
    file_registered = cam.depth_registered;
  } else {
    // TUM sequence names carry the camera ("rgbd_dataset_freiburg2_desk"); ICL-NUIM's do not, but
    // their folders are conventionally named after the dataset.
    std::string preset = "kinect";
    if (name.find("freiburg1") != std::string::npos || name.find("fr1") != std::string::npos) preset = "freiburg1";
    else if (name.find("freiburg2") != std::string::npos || name.find("fr2") != std::string::npos) preset = "freiburg2";
    else if (name.find("freiburg3") != std::string::npos || name.find("fr3") != std::string::npos) preset = "freiburg3";
    else if (name.find("icl") != std::string::npos || name.find("living_room") != std::string::npos) preset = "icl";
    else warn(options, dir.string() + ": no camera.txt and no camera in the folder name; using the '" + preset +
                           "' intrinsics preset");
    k = intrinsics_preset(preset);
  }
  const double scale = options.depth_scale > 0 ? options.depth_scale : file_scale.value_or(5000.0);
  // Registration: camera.txt's depth_registered, else the dataset the folder is named after. TUM
  // and ICL-NUIM ship depth registered to colour; 7-Scenes ships the Kinect's raw depth, which is
  // not (its cameras are a few centimetres apart), in folders named after it.
  const bool seven_scenes = name.find("7scenes") != std::string::npos || name.find("7-scenes") != std::string::npos ||
                            name.find("7_scenes") != std::string::npos;
  const bool registered = options.depth_registered.value_or(file_registered.value_or(!seven_scenes));
  return {k, scale, registered};
}

}  // namespace

TumFolderContents read_tum_folder(const fs::path& dir, const SourceOptions& options) {
  if (!fs::is_directory(dir)) throw IoError(dir.string() + ": not a folder");
  for (const char* required : {"rgb.txt", "depth.txt"})
    if (!fs::exists(dir / required)) throw IoError((dir / required).string() + ": missing (TUM layout needs it)");
  const auto rgb = read_tum_list(dir / "rgb.txt", options);
  const auto depth = read_tum_list(dir / "depth.txt", options);
  std::vector<double> ta, tb;
  for (const auto& s : rgb) ta.push_back(s.timestamp);
  for (const auto& s : depth) tb.push_back(s.timestamp);
  const auto matches = associate(ta, tb, options.max_time_difference);
  if (matches.empty())
    throw IoError(dir.string() + ": no colour and depth timestamps within " + std::to_string(options.max_time_difference) +
                  " s of each other");
  if (const std::size_t fewer = std::min(rgb.size(), depth.size()); matches.size() * 10 < fewer * 9)
    warn(options, dir.string() + ": only " + std::to_string(matches.size()) + " of " + std::to_string(rgb.size()) +
                      " colour frames have a depth frame within " + std::to_string(options.max_time_difference) +
                      " s (rgb.txt and depth.txt list " + std::to_string(rgb.size()) + " and " +
                      std::to_string(depth.size()) + " images)");
  std::vector<StampedPose> trajectory;
  if (fs::exists(dir / "groundtruth.txt")) trajectory = read_tum_trajectory(dir / "groundtruth.txt", options);
  const bool labels = options.labels && fs::is_directory(dir / "labels");

  const Camera cam = folder_camera(dir, options);
  std::vector<FrameRecord> records;
  std::size_t without_pose = 0;
  for (const auto& [i, j] : matches) {
    FrameRecord r;
    r.colour_timestamp = rgb[i].timestamp;
    r.timestamp = options.pose_time == SourceOptions::PoseTime::depth ? depth[j].timestamp : rgb[i].timestamp;
    r.rgb = dir / rgb[i].path;
    r.depth = dir / depth[j].path;
    if (labels) r.labels = dir / "labels" / fs::path(rgb[i].path).filename().replace_extension(".png");
    if (!trajectory.empty()) {
      r.gt_pose = interpolate_pose(trajectory, r.timestamp, options.max_pose_gap, options.max_time_difference);
      if (!r.gt_pose) ++without_pose;
    }
    records.push_back(std::move(r));
  }
  if (without_pose > 0)
    warn(options, (dir / "groundtruth.txt").string() + ": " + std::to_string(without_pose) + " of " +
                      std::to_string(records.size()) + " frames have no ground-truth pose near their time");
  const std::string description = "TUM folder " + dir.string() + " (" + std::to_string(records.size()) + " frames" +
                                  (trajectory.empty() ? "" : ", ground truth") + (labels ? ", labels" : "") + ")";
  return {std::move(records), cam.k, cam.depth_scale, description, cam.depth_registered};
}

std::unique_ptr<FrameSource> open_tum_folder(const fs::path& dir, const SourceOptions& options) {
  TumFolderContents folder = read_tum_folder(dir, options);
  return std::make_unique<FileListSource>(std::move(folder.records), folder.camera, DepthEncoding::scaled,
                                          folder.depth_scale, options, folder.description, folder.depth_registered);
}

std::unique_ptr<FrameSource> open_image_pair_folder(const fs::path& dir, const SourceOptions& options) {
  Intrinsics k = intrinsics_preset(options.intrinsics_preset.empty() ? "kinect" : options.intrinsics_preset);
  double scale = options.depth_scale > 0 ? options.depth_scale : 5000.0;
  bool registered = true;  // TUM's depth is registered to its colour
  if (fs::exists(dir / "camera.txt")) {
    const CameraFile cam = read_camera_file(dir / "camera.txt");
    if (options.intrinsics_preset.empty()) k = cam.intrinsics;
    if (options.depth_scale <= 0 && cam.depth_scale) scale = *cam.depth_scale;
    registered = cam.depth_registered.value_or(registered);
  }
  std::vector<FrameRecord> records;
  int n = 0;
  for (const char* which : {"prev", "curr"}) {
    FrameRecord r;
    r.timestamp = r.colour_timestamp = n++ / 30.0;  // the pair has no stamps: nominally consecutive 30 Hz frames
    r.rgb = dir / (std::string("img_") + which + ".png");
    r.depth = dir / (std::string("dep_") + which + ".png");
    const fs::path pose_file = dir / (std::string("pose_") + which + ".txt");
    if (fs::exists(pose_file)) {
      std::ifstream in(pose_file);
      double tx, ty, tz, qx, qy, qz, qw;
      if (!(in >> tx >> ty >> tz >> qx >> qy >> qz >> qw))
        throw IoError(pose_file.string() + ": expected 'tx ty tz qx qy qz qw'");
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
      pose.translation() = Eigen::Vector3d(tx, ty, tz);
      r.gt_pose = pose;
    }
    records.push_back(std::move(r));
  }
  return std::make_unique<FileListSource>(std::move(records), k, DepthEncoding::scaled, scale, options,
                                          "image pair " + dir.string(), registered);
}

}  // namespace semap::io
