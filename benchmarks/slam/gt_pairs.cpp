// Is a sequence's ground truth consistent with its own depth? For frame pairs (a, b) it registers
// frame b directly against frame a's level-0 vertex and normal maps, starting at the
// ground-truth relative pose, and prints how far the registration moved from it and the depth
// agreement (depth_agreement.hpp) at the ground-truth pose and at the registered one. With exact
// ground truth the registration stays put and both agree alike; a ground truth that drifted
// shows up as a large move towards a pose where the two depth images agree much better.
//
//   build/benchmarks/bench_gt_pairs [SEQUENCE_DIR] [--from A] [--step S] [--to B]
//   (default ../shared/data/7scenes-a, pairs (A, A+S), (A, A+2S), ... up to B; --help lists the
//   sequence options it shares with bench_slam)
#include "bench_options.hpp"
#include "depth_agreement.hpp"
#include "gpu/context.hpp"
#include "options/args.hpp"
#include "options/environment.hpp"
#include "sequences.hpp"
#include "slam/preprocess.hpp"
#include "slam/surfel_map.hpp"
#include "slam/tracker.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace semap;

double degrees(const Eigen::Isometry3d& p) { return Eigen::AngleAxisd(p.linear()).angle() * 180.0 / M_PI; }

int run(int argc, char** argv) {
  const std::vector<std::string> arguments(argv + 1, argv + argc);
  cli::Args args("bench_gt_pairs", "[SEQUENCE_DIR] [--from A] [--step S] [--to B] [OPTIONS]", arguments, "");
  const bench::SequenceOptions sequence = bench::read_sequence_options(args);
  constexpr long kMany = 1L << 30;
  const auto from = std::size_t(args.integer("from", 0, "frame a of every pair", 0, kMany));
  const auto step = std::size_t(args.integer("step", 10, "frames between the b of successive pairs", 1, kMany));
  const auto to = std::size_t(args.integer("to", 150, "last frame b", 0, kMany));
  const std::filesystem::path dir = args.positional("SEQUENCE_DIR", "TUM-layout folder (default ../shared/data/7scenes-a)")
                                        .value_or((std::filesystem::path(SEMAP_SOURCE_DIR) / ".." / "shared" / "data" / "7scenes-a").string());
  if (args.help_requested()) {
    std::cout << args.help();
    return 0;
  }
  args.finish();
  if (to <= from) throw std::invalid_argument("need --to > --from");
  const auto seq = bench::open_tum_layout(dir, to + 1, sequence);
  if (seq->size() <= to) throw std::invalid_argument(dir.string() + " has only " + std::to_string(seq->size()) + " frames");

  gpu::Context ctx{cli::default_context_config()};
  const slam::PreprocessConfig pre_config{};
  slam::Preprocess pre(ctx, seq->image_size, seq->intrinsics, pre_config);
  slam::TrackerConfig tc;  // the SLAM defaults, with the plausibility limits opened for wide baselines
  tc.max_translation_m = 1.0f;
  tc.max_rotation_deg = 60.0f;
  slam::Tracker tracker(ctx, tc);
  slam::RenderTarget model(ctx, seq->image_size, seq->intrinsics);
  gpu::CommandStream s(ctx);

  const auto fa = seq->frame(from);
  if (!fa.gt) throw std::invalid_argument("frame " + std::to_string(from) + " has no ground truth");
  pre.upload(fa.depth, fa.rgba);
  s.begin();
  pre.record(s);
  s.copy(pre.level(0).vertices, model.vertices);
  s.copy(pre.level(0).normals, model.normals);
  s.submit();
  s.wait();
  std::printf("%s: frame b registered onto frame a = %zu from the ground-truth relative pose\n", seq->name.c_str(), from);
  std::printf("%5s %9s %9s %9s %9s %8s | %-20s | %-20s\n", "b", "gt mm", "gt deg", "moved mm", "moved deg", "inliers",
              "at gt: <2cm, med dz", "registered: <2cm, med");
  for (std::size_t b = from + step; b <= to; b += step) {
    const auto fb = seq->frame(b);
    if (!fb.gt) continue;
    pre.upload(fb.depth, fb.rgba);
    s.begin();
    pre.record(s);
    const auto r = slam::track_frame(tracker, s, pre, model, *fa.gt, *fb.gt, slam::pixels_in_range(fb.depth, pre_config.range));
    const Eigen::Isometry3d rel = fa.gt->inverse() * *fb.gt, moved = fb.gt->inverse() * r.pose;
    const auto at_gt = bench::pair_agreement(fa, *fa.gt, fb, *fb.gt, seq->intrinsics, seq->image_size);
    const auto at_reg = bench::pair_agreement(fa, *fa.gt, fb, r.pose, seq->intrinsics, seq->image_size);
    std::printf("%5zu %9.1f %9.2f %9.1f %9.2f %8.2f | %6.1f%% %8.1f mm | %6.1f%% %8.1f mm%s\n", b,
                rel.translation().norm() * 1e3, degrees(rel), moved.translation().norm() * 1e3, degrees(moved),
                r.inlier_ratio, 100 * at_gt.share(), at_gt.median_dz_m * 1e3, 100 * at_reg.share(),
                at_reg.median_dz_m * 1e3, r.ok ? "" : ("  (rejected: " + r.failure + ")").c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench_gt_pairs: " << e.what() << "\n";
    return 1;
  }
}
