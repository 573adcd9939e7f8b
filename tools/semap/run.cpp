// `semap run SEQUENCE --out DIR` (early form): dense SLAM over a sequence, writing
// DIR/trajectory.txt (TUM format), DIR/map.ply (surfels), DIR/view.png (the map rendered at the
// last pose) and DIR/stats.json (frames, tracking failures, surfels, per-stage median GPU ms).
#include "export/image.hpp"
#include "export/ply.hpp"
#include "export/trajectory.hpp"
#include "gpu/context.hpp"
#include "io/frame_source.hpp"
#include "semap/args.hpp"
#include "semap/command.hpp"
#include "slam/dense_slam.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace {

int run(std::span<const std::string> argv) {
  semap::cli::Args args("run", "SEQUENCE --out DIR [--frames N] [--start K] [--width W --height H] [--device D]", argv);
  const auto out_dir = args.optional_text("out", "output folder (created)");
  const long frames = args.integer("frames", 0, "process at most N frames (0: all)", 0, 100000000);
  const long start = args.integer("start", 0, "skip the first K frames", 0, 100000000);
  const long width = args.integer("width", 320, "processing width", 16, 4096);
  const long height = args.integer("height", 240, "processing height", 16, 4096);
  const std::string device = args.text("device", "", "Vulkan device by index or name substring");
  const long capacity = args.integer("capacity", 2'000'000, "surfel capacity", 1000, 2'000'000);
  const bool gt_start = args.flag("gt-start", "start at the sequence's first ground-truth pose (else identity)");
  const bool quiet = args.flag("quiet", "no per-frame progress");
  const auto sequence = args.positional("SEQUENCE", "TUM/ICL-NUIM folder, synth[:SEED], ... (see io::open_source)");
  if (args.help_requested()) {
    std::cout << args.help();
    return 0;
  }
  args.finish();
  if (!sequence || !out_dir) throw semap::cli::UsageError("run: SEQUENCE and --out are required");
  std::filesystem::create_directories(*out_dir);
  const std::filesystem::path out(*out_dir);

  semap::io::SourceOptions options;
  options.start = std::size_t(start);
  options.max_frames = std::size_t(frames);
  options.width = int(width);
  options.height = int(height);
  auto source = semap::io::open_source(*sequence, options);
  const auto& k = source->intrinsics();
  semap::gpu::ContextConfig cc;
  cc.device = device;
  semap::gpu::Context ctx(cc);
  semap::slam::SlamConfig config;
  config.map.capacity = std::uint32_t(capacity);
  const semap::ImageSize size{std::uint32_t(k.width), std::uint32_t(k.height)};
  const glm::vec4 intrinsics(k.fx, k.fy, k.cx, k.cy);
  std::cerr << "semap run: " << source->description() << " on " << ctx.info().name << "\n";

  std::unique_ptr<semap::slam::DenseSlam> slam;
  semap::exporter::Trajectory trajectory;
  std::size_t processed = 0, timed = 0;
  double wall_s = 0;
  while (auto frame = source->next()) {
    if (!slam) {
      const Eigen::Isometry3d first = gt_start && frame->gt_pose ? *frame->gt_pose : Eigen::Isometry3d::Identity();
      slam = std::make_unique<semap::slam::DenseSlam>(ctx, size, intrinsics, config, first);
    }
    if (!frame->depth.isContinuous() || !frame->rgb.isContinuous())
      throw std::runtime_error("run: frame images must be continuous");
    const std::span<const float> depth(frame->depth.ptr<float>(), frame->depth.total());
    const auto rgba = semap::slam::pack_rgba({frame->rgb.data, frame->rgb.total() * 3});
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = slam->process(depth, rgba);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (processed >= config.warmup_frames) {
      wall_s += dt;
      ++timed;
    }
    trajectory.push_back({frame->timestamp, r.pose});
    ++processed;
    if (!quiet && (processed % 25 == 0 || !r.tracked))
      std::cerr << "frame " << frame->index << (r.tracked ? "" : " tracking failed: " + r.tracking.failure)
                << ", surfels " << slam->map().counts().surfels << "\n";
  }
  if (!slam) throw std::runtime_error("run: the sequence has no frames");

  semap::exporter::write_tum_trajectory(out / "trajectory.txt", trajectory);
  const auto surfels = slam->map().download();
  semap::exporter::write_surfel_ply(out / "map.ply", surfels);
  semap::slam::RenderTarget view(ctx, size, intrinsics);
  const auto rgb = slam->render_view(trajectory.back().pose, view, config.map.stable_conf);
  semap::exporter::write_rgb_png(out / "view.png", rgb, int(size.width), int(size.height));

  std::ofstream stats(out / "stats.json");
  stats << std::setprecision(6) << "{\n  \"frames\": " << processed << ",\n  \"fps\": " << (wall_s > 0 ? timed / wall_s : 0)
        << ",\n  \"tracking_failures\": " << slam->failures() << ",\n  \"surfels\": " << surfels.size()
        << ",\n  \"surfels_refused\": " << slam->map().counts().refused << ",\n  \"stages_ms\": {";
  bool first = true;
  for (const auto& [stage, ms] : slam->stage_statistics().medians_ms()) {
    stats << (first ? "" : ", ") << "\"" << stage << "\": " << ms;
    first = false;
  }
  stats << "},\n  \"device\": \"" << ctx.info().name << "\",\n  \"mode\": \"geometric\"\n}\n";
  std::cerr << "semap run: " << processed << " frames, " << slam->failures() << " tracking failures, "
            << surfels.size() << " surfels -> " << out << "\n";
  return 0;
}

SEMAP_COMMAND(run, "run", "dense SLAM over a sequence: trajectory, surfel map (PLY), view (PNG), stats", run);

}  // namespace
