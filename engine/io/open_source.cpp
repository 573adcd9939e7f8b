// open_source: recognise what a path names and open the matching source.
#include "io/dataset_sources.hpp"
#include "io/frame_source.hpp"
#include "io/openni_source.hpp"
#include "io/prefetch_source.hpp"
#include "io/synth_source.hpp"
#include "io/tum_source.hpp"

#include <algorithm>

namespace semap::io {

namespace {

namespace fs = std::filesystem;

bool has_files_like(const fs::path& dir, char prefix, const std::string& ext) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 2 && name[0] == prefix && name[1] == '-' && e.path().extension() == ext) return true;
  }
  return false;
}

// Folders and image files: everything read from disk frame by frame.
std::unique_ptr<FrameSource> open_files(const fs::path& path, const SourceOptions& options) {
  const std::string text = path.string();
  if (fs::is_directory(path)) {
    if (fs::exists(path / "rgb.txt")) return open_tum_folder(path, options);
    if (fs::exists(path / "img_prev.png")) return open_image_pair_folder(path, options);
    if (fs::is_directory(path / "image") && fs::is_directory(path / "depth")) return open_sun_frame(path, options);
    if (has_files_like(path, 'r', ".ppm")) return open_nyu_dump(path, options);
    throw IoError(text + ": not a known layout (TUM folder with rgb.txt, tum-pairs img_prev.png, SUN image/ + "
                         "depth/, NYU raw dump r-*.ppm)");
  }
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".ppm") return open_single_frame(path, options);
  throw IoError(text + ": not a known input (a folder, a colour image, an .oni file, 'openni[:URI]', 'synth[:SEED]')");
}

}  // namespace

std::unique_ptr<FrameSource> open_source(const fs::path& path, const SourceOptions& options) {
  const std::string text = path.string();
  if (text == "synth" || text.rfind("synth:", 0) == 0) {
    SynthOptions synth;
    synth.width = options.width, synth.height = options.height;
    if (text.size() > 6) {
      try {
        synth.seed = std::stoull(text.substr(6));
      } catch (const std::exception&) {
        throw IoError("'" + text + "': expected synth:SEED with an unsigned integer seed");
      }
    }
    return std::make_unique<SyntheticSource>(synth, options);
  }
  if (text == "openni" || text.rfind("openni:", 0) == 0)
    return open_openni(text.size() > 7 ? text.substr(7) : std::string(), options);
  if (!fs::exists(path)) throw IoError(text + ": no such file or folder");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".oni") return open_openni(text, options);
  if (options.prefetch) return with_prefetch(options, [&](const SourceOptions& o) { return open_files(path, o); });
  return open_files(path, options);
}

}  // namespace semap::io
