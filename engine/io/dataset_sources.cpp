#include "io/dataset_sources.hpp"

#include "io/file_list_source.hpp"
#include "io/tum_source.hpp"

#include <algorithm>
#include <fstream>
#include <map>

namespace semap::io {

namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::vector<fs::path> sorted_files(const fs::path& dir, const std::vector<std::string>& extensions) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() &&
        std::find(extensions.begin(), extensions.end(), lower(e.path().extension().string())) != extensions.end())
      files.push_back(e.path());
  std::sort(files.begin(), files.end());  // directory order is not portable
  return files;
}

Intrinsics preset_or(const SourceOptions& options, const char* fallback) {
  return intrinsics_preset(options.intrinsics_preset.empty() ? fallback : options.intrinsics_preset);
}

// "r-1294886363.011060-3164794231.ppm" -> 1294886363.011060
std::optional<double> dump_time(const fs::path& file) {
  const std::string name = file.filename().string();
  if (name.size() < 3 || name[1] != '-') return std::nullopt;
  try {
    return std::stod(name.substr(2, name.find('-', 2) - 2));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

std::unique_ptr<FrameSource> open_nyu_dump(const fs::path& dir, const SourceOptions& options) {
  std::vector<std::pair<double, fs::path>> colour, depth;
  for (const auto& f : sorted_files(dir, {".ppm", ".pgm"})) {
    const auto t = dump_time(f);
    const char kind = f.filename().string()[0];
    if (!t) continue;
    if (kind == 'r') colour.emplace_back(*t, f);
    else if (kind == 'd') depth.emplace_back(*t, f);
  }
  if (colour.empty() || depth.empty()) throw IoError(dir.string() + ": no r-*.ppm / d-*.pgm files (NYU raw dump)");
  std::sort(colour.begin(), colour.end());
  std::sort(depth.begin(), depth.end());
  std::vector<double> ta, tb;
  for (const auto& c : colour) ta.push_back(c.first);
  for (const auto& d : depth) tb.push_back(d.first);
  // The Kinect's colour and depth run unsynchronised at ~30 Hz: accept up to half a frame apart.
  const auto matches = associate(ta, tb, std::max(options.max_time_difference, 0.017));
  std::vector<FrameRecord> records;
  for (const auto& [i, j] : matches)
    records.push_back({options.pose_time == SourceOptions::PoseTime::depth ? depth[j].first : colour[i].first,
                       colour[i].first, colour[i].second, depth[j].second, {}, {}});
  if (records.empty()) throw IoError(dir.string() + ": no colour and depth frames close enough in time");
  return std::make_unique<FileListSource>(std::move(records), preset_or(options, "nyu"), DepthEncoding::nyu_disparity,
                                          1.0, options, "NYU raw dump " + dir.string(),
                                          /*depth_registered=*/false);  // the Kinect's raw depth camera
}

std::unique_ptr<FrameSource> open_sun_frame(const fs::path& dir, const SourceOptions& options) {
  const auto images = sorted_files(dir / "image", {".jpg", ".png"});
  const auto depths = sorted_files(dir / "depth", {".png"});
  if (images.empty() || depths.empty()) throw IoError(dir.string() + ": needs image/*.jpg and depth/*.png (SUN RGB-D)");
  if (images.size() != depths.size())
    throw IoError(dir.string() + ": " + std::to_string(images.size()) + " colour but " + std::to_string(depths.size()) +
                  " depth images");
  Intrinsics k = preset_or(options, "kinect");
  if (options.intrinsics_preset.empty() && fs::exists(dir / "intrinsics.txt")) {
    std::ifstream in(dir / "intrinsics.txt");
    double m[9];
    for (double& v : m)
      if (!(in >> v)) throw IoError((dir / "intrinsics.txt").string() + ": expected a 3x3 matrix");
    k.fx = float(m[0]), k.cx = float(m[2]), k.fy = float(m[4]), k.cy = float(m[5]);
  }
  std::vector<FrameRecord> records;
  for (std::size_t i = 0; i < images.size(); ++i) records.push_back({double(i) / 30.0, double(i) / 30.0, images[i], depths[i], {}, {}});
  const DepthEncoding enc =
      options.depth_encoding == DepthEncoding::automatic ? DepthEncoding::sun_rotated : options.depth_encoding;
  return std::make_unique<FileListSource>(std::move(records), k, enc,
                                          options.depth_scale > 0 ? options.depth_scale : 1000.0, options,
                                          "SUN RGB-D frame " + dir.string(), /*depth_registered=*/true);
}

std::unique_ptr<FrameSource> open_single_frame(const fs::path& colour, const SourceOptions& options) {
  const std::string stem = colour.stem().string();
  std::vector<fs::path> candidates;
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"color", "depth"}, {"colour", "depth"}, {"rgb", "depth"}, {"image", "depth"}, {"img", "dep"}}) {
    const std::string l = lower(stem);
    const auto at = l.rfind(from);
    if (at == std::string::npos) continue;
    const std::string name = stem.substr(0, at) + to + stem.substr(at + from.size());
    for (const char* ext : {".png", ".pgm"}) candidates.push_back(colour.parent_path() / (name + ext));
  }
  const auto depth = std::find_if(candidates.begin(), candidates.end(), [](const fs::path& p) { return fs::exists(p); });
  if (depth == candidates.end())
    throw IoError(colour.string() + ": no depth image beside it (looked for *depth*.png / .pgm)");
  DepthEncoding enc = options.depth_encoding;
  if (enc == DepthEncoding::automatic) {
    if (lower(depth->extension().string()) == ".pgm") enc = DepthEncoding::nyu_disparity;
    else if (lower(depth->filename().string()).find("sun") != std::string::npos) enc = DepthEncoding::sun_rotated;
    else enc = DepthEncoding::scaled;
  }
  const Intrinsics k = preset_or(options, enc == DepthEncoding::nyu_disparity ? "nyu" : "kinect");
  std::vector<FrameRecord> records{{0.0, 0.0, colour, *depth, {}, {}}};
  return std::make_unique<FileListSource>(std::move(records), k, enc,
                                          options.depth_scale > 0 ? options.depth_scale : 5000.0, options,
                                          "frame " + colour.string(),
                                          // NYU's raw disparity is the depth camera's own view
                                          /*depth_registered=*/enc != DepthEncoding::nyu_disparity);
}

}  // namespace semap::io
