#include "io/synth_source.hpp"

#include "base/classes.hpp"
#include "io/synth_random.hpp"
#include "io/tum_source.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <thread>

namespace semap::io {

namespace fs = std::filesystem;

Intrinsics synth_intrinsics(int width, int height) {
  const float s = float(width) / 640.0f;
  return {525.0f * s, 525.0f * s, 320.0f * s - 0.5f, 240.0f * s - 0.5f, width, height};
}

namespace {

std::uint64_t frame_seed(std::uint64_t seed, std::size_t frame) { return synth::hash(seed, 0xf7a3e, frame); }

std::string stem(std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", i);
  return buf;
}

unsigned thread_count(unsigned requested) {
  return requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

// Runs job(i) for i in [0, n) on `threads` threads; rethrows the first failure.
template <typename Job>
void parallel_for(std::size_t n, unsigned threads, Job job) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<std::size_t>(threads, n); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

void write_png(const fs::path& file, const cv::Mat& img) {
  static const std::vector<int> params{cv::IMWRITE_PNG_COMPRESSION, 1};
  if (!cv::imwrite(file.string(), img, params)) throw IoError(file.string() + ": cannot write");
}

cv::Mat depth_u16(const cv::Mat& depth_m) {
  cv::Mat out(depth_m.size(), CV_16UC1);
  for (int y = 0; y < depth_m.rows; ++y)
    for (int x = 0; x < depth_m.cols; ++x)
      out.at<std::uint16_t>(y, x) = std::uint16_t(std::clamp(std::lround(depth_m.at<float>(y, x) * 5000.0f), 0L, 65534L));
  return out;
}

void write_frame(const fs::path& dir, std::size_t i, const synth::RenderedFrame& f) {
  cv::Mat bgr;
  cv::cvtColor(f.rgb, bgr, cv::COLOR_RGB2BGR);
  write_png(dir / "rgb" / (stem(i) + ".png"), bgr);
  write_png(dir / "depth" / (stem(i) + ".png"), depth_u16(f.depth));
  write_png(dir / "labels" / (stem(i) + ".png"), f.labels);
}

void write_lists(const fs::path& dir, const std::vector<StampedPose>& poses, const Intrinsics& k,
                 const std::string& what) {
  std::ofstream rgb(dir / "rgb.txt"), depth(dir / "depth.txt");
  if (!rgb || !depth) throw IoError(dir.string() + ": cannot write rgb.txt / depth.txt");
  rgb << "# " << what << ": colour images\n# timestamp filename\n";
  depth << "# " << what << ": depth images, uint16 PNG, metres x 5000, 0 = no reading\n# timestamp filename\n";
  char buf[64];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.6f ", poses[i].timestamp);
    rgb << buf << "rgb/" << stem(i) << ".png\n";
    depth << buf << "depth/" << stem(i) << ".png\n";
  }
  rgb.close();
  depth.close();
  if (!rgb || !depth) throw IoError(dir.string() + ": error writing rgb.txt / depth.txt (disk full?)");
  write_tum_trajectory(dir / "groundtruth.txt", poses);
  write_camera_file(dir / "camera.txt", k, 5000.0, what + ": pinhole intrinsics shared by colour, depth and labels");
}

void make_dirs(const fs::path& dir) {
  for (const char* sub : {"rgb", "depth", "labels"}) fs::create_directories(dir / sub);
}

}  // namespace

SyntheticSource::SyntheticSource(SynthOptions synth, const SourceOptions& options)
    : synth_(std::move(synth)), room_(synth::generate_room(synth_.seed, synth_.room)),
      trajectory_(room_, synth_.seed, synth_.motion), intrinsics_(synth_intrinsics(synth_.width, synth_.height)),
      depth_registered_(options.depth_registered.value_or(true)) {
  const std::size_t total = options.max_frames > 0 ? options.start + options.max_frames : synth_.frames;
  next_ = std::min(options.start, total);
  end_ = total;
}

std::string SyntheticSource::description() const {
  return "synthetic room (seed " + std::to_string(synth_.seed) + ", " + std::to_string(room_.faces.size()) + " polygons, " +
         (synth_.motion == synth::Motion::fast ? "fast" : "handheld") + " motion)";
}

Eigen::Isometry3d SyntheticSource::pose_at(std::size_t frame) const {
  return trajectory_.pose(double(frame) / synth_.fps);
}

synth::RenderedFrame SyntheticSource::render_frame(std::size_t frame) const {
  return synth::render(room_, intrinsics_, pose_at(frame), frame_seed(synth_.seed, frame), synth_.render);
}

std::optional<Frame> SyntheticSource::next() {
  if (next_ >= end_) return std::nullopt;
  Frame f = ahead_.valid() ? ahead_.get() : frame(next_);
  ++next_;
  // Frames are pure functions of (room, pose, seed): rendering one early changes no byte.
  if (synth_.prefetch && next_ < end_) ahead_ = std::async(std::launch::async, [this, i = next_] { return frame(i); });
  return f;
}

Frame SyntheticSource::frame(std::size_t i) const {
  synth::RenderedFrame r = render_frame(i);
  Frame f;
  f.index = i;
  f.timestamp = f.colour_timestamp = double(i) / synth_.fps;
  f.rgb = r.rgb;
  f.depth = r.depth;
  f.labels = r.labels;
  f.gt_pose = pose_at(i);
  f.name = "synth-" + std::to_string(synth_.seed) + "/" + stem(i);
  return f;
}

void ClassCounts::add(const cv::Mat& labels) {
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) ++pixels[labels.at<std::uint8_t>(y, x)];
  ++frames;
}

void ClassCounts::add(const ClassCounts& other) {
  for (std::size_t c = 0; c < pixels.size(); ++c) pixels[c] += other.pixels[c];
  frames += other.frames;
}

ClassCounts write_sequence(const fs::path& dir, const SynthOptions& options) {
  make_dirs(dir);
  const SyntheticSource source(options);
  std::vector<ClassCounts> counts(options.frames);
  parallel_for(options.frames, thread_count(options.threads), [&](std::size_t i) {
    const synth::RenderedFrame f = source.render_frame(i);
    write_frame(dir, i, f);
    counts[i].add(f.labels);
  });
  std::vector<StampedPose> poses;
  for (std::size_t i = 0; i < options.frames; ++i) poses.push_back({double(i) / options.fps, source.pose_at(i)});
  write_lists(dir, poses, source.intrinsics(), "semap synth seed " + std::to_string(options.seed));
  ClassCounts total;
  for (const auto& c : counts) total.add(c);
  return total;
}

TrainingSetSummary write_training_set(const fs::path& dir, const TrainingSetOptions& options) {
  TrainingSetSummary summary;
  const std::size_t val_rooms =
      options.rooms < 2 ? 0 : std::max<std::size_t>(1, std::size_t(std::lround(double(options.rooms) * options.val_fraction)));
  const Intrinsics k = synth_intrinsics(options.width, options.height);
  const unsigned threads = thread_count(options.threads);
  for (std::size_t r = 0; r < options.rooms; ++r) {
    const bool val = r >= options.rooms - val_rooms;  // the last rooms are held out
    char name[32];
    std::snprintf(name, sizeof name, "room_%04zu", r);
    const fs::path room_dir = dir / (val ? "val" : "train") / name;
    make_dirs(room_dir);
    const std::uint64_t room_seed = synth::hash(options.seed, 0x200f, r);
    const synth::Room room = synth::generate_room(room_seed, options.room);
    std::vector<ClassCounts> counts(options.views);
    std::vector<StampedPose> poses(options.views);
    parallel_for(options.views, threads, [&](std::size_t v) {
      const Eigen::Isometry3d pose = synth::random_view(room, synth::hash(room_seed, 0x71e3, v));
      const synth::RenderedFrame f = synth::render(room, k, pose, frame_seed(room_seed, v), options.render);
      write_frame(room_dir, v, f);
      counts[v].add(f.labels);
      poses[v] = {double(v) / 30.0, pose};
    });
    write_lists(room_dir, poses, k, std::string("semap synth training room ") + name);
    for (const auto& c : counts) (val ? summary.val : summary.train).add(c);
    ++(val ? summary.val_rooms : summary.train_rooms);
  }
  // A summary the training code can read without walking the folders.
  std::ofstream json(dir / "dataset.json");
  if (!json) throw IoError((dir / "dataset.json").string() + ": cannot write");
  auto split = [&](const char* key, std::size_t rooms, const ClassCounts& c, bool last) {
    std::uint64_t total = 0;
    for (auto p : c.pixels) total += p;
    json << "  \"" << key << "\": {\"rooms\": " << rooms << ", \"frames\": " << c.frames << ", \"class_fraction\": {";
    for (int i = 0; i < class_count; ++i) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6f", total ? double(c.pixels[std::size_t(i)]) / double(total) : 0.0);
      json << (i ? ", " : "") << "\"" << class_names[std::size_t(i)] << "\": " << buf;
    }
    json << "}}" << (last ? "\n" : ",\n");
  };
  json << "{\n  \"generator\": \"semap synth --training-set\",\n  \"seed\": " << options.seed << ",\n  \"rooms\": "
       << options.rooms << ",\n  \"views_per_room\": " << options.views << ",\n  \"width\": " << options.width
       << ",\n  \"height\": " << options.height
       << ",\n  \"layout\": \"SPLIT/room_NNNN/{rgb,depth,labels}/NNNNNN.png + rgb.txt depth.txt groundtruth.txt "
          "camera.txt; depth uint16 metres x 5000; labels class ids 0-13\",\n  \"classes\": [";
  for (int i = 0; i < class_count; ++i) json << (i ? ", " : "") << "\"" << class_names[std::size_t(i)] << "\"";
  json << "],\n";
  split("train", summary.train_rooms, summary.train, false);
  split("val", summary.val_rooms, summary.val, true);
  json << "}\n";
  return summary;
}

}  // namespace semap::io
