// SLAM benchmark (issues 4, 14): accuracy (ATE/RPE) and per-stage GPU medians of the dense SLAM
// loop on the synthetic handheld sequence, a synthetic room, ../shared/data/7scenes-a and
// ../shared/data/tum-fr1-rpy (motion-capture ground truth), with Open3D's RGB-D
// odometry chained frame to frame on the same frames for comparison when it was found at
// configure time. Each sequence is one Google Benchmark run (one iteration) whose counters are
// the figures; --frames limits the frames, --json names a file for them, --open3d=off leaves
// Open3D out and --open3d=only runs Open3D alone (a quick look at the reference without the
// minutes our loop takes on lavapipe); `bench_slam --help` lists the SLAM settings it takes
// (bench_options.hpp). Open3D runs on OpenMP: on a shared or small machine set
// OMP_NUM_THREADS=1 for its timing (see open3d_odometry.cpp).
#include "bench_options.hpp"
#include "depth_agreement.hpp"
#include "export/trajectory.hpp"
#include "gpu/context.hpp"
#include "options/args.hpp"
#include "options/environment.hpp"
#include "sequences.hpp"
#include "slam/dense_slam.hpp"

#include <cmath>
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <map>
#include <string>

#ifdef SEMAP_BENCH_OPEN3D
#include "open3d_odometry.hpp"
#endif

namespace semap::bench {
namespace {

std::filesystem::path data_dir() {
  if (const char* e = std::getenv("SEMAP_DATA"); e && *e) return e;
  return std::filesystem::path(SEMAP_SOURCE_DIR) / ".." / "shared" / "data";
}

SlamBenchOptions& options() {
  static SlamBenchOptions o;
  return o;
}

std::size_t frame_limit(std::size_t fallback) { return options().frames ? options().frames : fallback; }

gpu::Context& context() {
  static gpu::Context ctx{cli::default_context_config()};
  return ctx;
}

std::map<std::string, std::map<std::string, double>>& figures() {
  static std::map<std::string, std::map<std::string, double>> f;
  return f;
}

#ifdef SEMAP_BENCH_OPEN3D
// Evaluated exactly as ours (exporter::evaluate: TUM association, rigid Umeyama, RPE step 1).
exporter::Trajectory run_open3d(benchmark::State& state, const Sequence& seq) {
  const auto o = open3d_odometry(seq, options().verbose);
  const auto e = exporter::evaluate(o.ground_truth, o.estimate);
  auto& fig = figures()[seq.name];
  fig["frames"] = double(seq.size());
  fig["open3d_odometry_ate_rmse_m"] = e.ate_rmse_m;
  fig["open3d_odometry_rpe_trans_m"] = e.rpe_trans_m;
  fig["open3d_odometry_rpe_rot_deg"] = e.rpe_rot_deg;
  fig["open3d_odometry_failures"] = double(o.failures);
  fig["open3d_odometry_ms_per_frame"] = o.ms_per_frame;
  fig["open3d_odometry_threads"] = o.threads;
  state.counters["open3d_ate_cm"] = e.ate_rmse_m * 100;
  state.counters["open3d_rpe_mm"] = e.rpe_trans_m * 1000;
  state.counters["open3d_failures"] = double(o.failures);
  state.counters["open3d_ms"] = o.ms_per_frame;
  state.counters["open3d_threads"] = o.threads;
  return o.estimate;
}
#endif

// Depth agreement (depth_agreement.hpp) of each trajectory at gaps of 10, 30 and 60 frames,
// every 10th pair; --no-agreement leaves it out.
void report_agreement(benchmark::State& state, const Sequence& seq,
                      const std::map<std::string, const exporter::Trajectory*>& trajectories) {
  if (!options().agreement) return;
  auto& fig = figures()[seq.name];
  for (const std::size_t gap : {10, 30, 60})
    for (const auto& [who, trajectory] : trajectories) {
      if (trajectory->empty()) continue;
      const auto a = depth_agreement(seq, *trajectory, gap, 10);
      const std::string key = "agreement_gap" + std::to_string(gap) + "_" + who;
      fig[key + "_within_2cm"] = a.within_2cm;
      fig[key + "_median_dz_m"] = a.median_dz_m;
      fig[key + "_pairs"] = double(a.pairs);
      if (gap == 30) state.counters["agree30_" + who] = a.within_2cm * 100;
    }
}

void run_sequence(benchmark::State& state, const Sequence& seq) {
  const SlamBenchOptions& o = options();
  for (auto _ : state) {
    exporter::Trajectory open3d;
#ifdef SEMAP_BENCH_OPEN3D
    if (o.open3d != Open3dMode::off) open3d = run_open3d(state, seq);
#endif
    if (o.open3d == Open3dMode::only) continue;
    slam::SlamConfig config = o.slam;
    config.depth_registered = seq.depth_registered;
    const auto first = seq.frame(0);
    slam::DenseSlam slam(context(), seq.image_size, seq.intrinsics, config,
                         first.gt.value_or(Eigen::Isometry3d::Identity()));
    exporter::Trajectory est, gt;
    double wall_s = 0;
    std::size_t timed = 0;
    std::optional<Eigen::Isometry3d> prev_gt;
    Eigen::Isometry3d prev_pose = Eigen::Isometry3d::Identity();
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const auto f = i == 0 ? first : seq.frame(i);
      const auto t0 = std::chrono::steady_clock::now();
      const bool gt_map = i < o.gt_map_frames;
      if (o.gt_motion_guess && f.gt && prev_gt) slam.set_motion_guess(prev_gt->inverse() * *f.gt);
      const auto r = slam.process(f.depth, f.rgba, gt_map ? f.gt : std::nullopt, f.timestamp);
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (i >= config.warmup_frames) {
        wall_s += dt;
        ++timed;
      }
      est.push_back({f.timestamp, r.pose});
      if (o.model_check) {
        const auto mv = slam.model().vertices.download();
        double sum = 0, worst = 0;
        std::vector<double> all;
        std::size_t n = 0, holes = 0;
        for (std::size_t k = 0; k < mv.size(); ++k) {
          if (f.depth[k] <= 0) continue;
          if (mv[k].w == 0) { ++holes; continue; }
          const double dz = std::abs(mv[k].z - f.depth[k]);
          sum += dz; worst = std::max(worst, dz); ++n; all.push_back(dz);
        }
        std::sort(all.begin(), all.end());
        std::cerr << "model " << i << " median dz " << all[all.size() / 2] << " p90 " << all[all.size() * 9 / 10] << " mean dz " << sum / n << " max " << worst << " holes " << holes << "\n";
      }
      if (o.verbose) {
        // The step error: this frame's tracked motion from the previous frame's pose against the
        // ground truth's (with --gt-map-frames the previous pose is the ground truth's).
        double step_r = -1, step_t = -1, gt_step = -1;
        if (f.gt && prev_gt) {
          const Eigen::Isometry3d g = prev_gt->inverse() * *f.gt;
          const Eigen::Isometry3d d = g.inverse() * (prev_pose.inverse() * r.tracking.pose);
          step_r = Eigen::AngleAxisd(d.linear()).angle() * 57.2958;
          step_t = d.translation().norm();
          gt_step = Eigen::AngleAxisd(g.linear()).angle() * 57.2958;
        }
        std::cerr << seq.name << " " << i << (r.tracked ? " ok " : " FAIL ") << r.tracking.failure << " inl "
                  << r.tracking.inlier_ratio << " rms " << r.tracking.rms_m << " cond " << r.tracking.condition
                  << " it " << r.tracking.iterations << " scale " << r.tracking.icp_scale_m << " pscale "
                  << r.tracking.photometric_scale << " gate " << r.tracking.gate_m << " eig " << r.tracking.eigen_ratio << " info " << r.tracking.weakest_info << " weak "
                  << r.tracking.weak_directions << "/" << r.tracking.weak_max << " predsd " << r.tracking.weakest_prediction_sd * 1000 << " weakest "
                  << r.tracking.weakest.transpose().format(Eigen::IOFormat(2, Eigen::DontAlignCols, ",", ",")) << " surfels " << slam.map().counts().surfels << " err "
                  << (f.gt ? (f.gt->translation() - r.pose.translation()).norm() : -1.0) << " rot err "
                  << (f.gt ? Eigen::AngleAxisd((f.gt->inverse() * r.pose).linear()).angle() * 57.2958 : -1.0)
                  << " gt step deg " << gt_step << " step err deg " << step_r << " mm " << step_t * 1000 << "\n";
      }
      prev_gt = f.gt;
      prev_pose = r.pose;
      if (f.gt) gt.push_back({f.timestamp, *f.gt});
    }
    const auto e = exporter::evaluate(gt, est);
    if (o.trajectories) {
      std::filesystem::create_directories(*o.trajectories);
      exporter::write_tum_trajectory(*o.trajectories / (seq.name + ".est.txt"), est);
      exporter::write_tum_trajectory(*o.trajectories / (seq.name + ".gt.txt"), gt);
    }
    auto& fig = figures()[seq.name];
    fig["frames"] = double(seq.size());
    fig["ate_rmse_m"] = e.ate_rmse_m;
    fig["rpe_trans_m"] = e.rpe_trans_m;
    fig["rpe_rot_deg"] = e.rpe_rot_deg;
    fig["tracking_failures"] = slam.failures();
    fig["tracking_recoveries"] = slam.recoveries();
    fig["degenerate_frames"] = slam.degenerate_frames();
    fig["depth_registered"] = seq.depth_registered ? 1.0 : 0.0;
    fig["rgb_weight"] = slam.config().tracker.rgb_weight;
    fig["ate_max_m"] = e.ate_max_m;
    fig["rpe_trans_max_m"] = e.rpe_trans_max_m;
    fig["rpe_rot_max_deg"] = e.rpe_rot_max_deg;
    fig["rpe_1s_trans_m"] = e.rpe_1s_trans_m;
    fig["rpe_1s_rot_deg"] = e.rpe_1s_rot_deg;
    fig["surfels"] = slam.map().counts().surfels;
    fig["fps"] = timed / wall_s;
    for (const auto& [stage, ms] : slam.stage_statistics().medians_ms()) fig["ms_" + stage] = ms;
    state.counters["ate_cm"] = e.ate_rmse_m * 100;
    state.counters["rpe_mm"] = e.rpe_trans_m * 1000;
    state.counters["failures"] = slam.failures();
    state.counters["recovered"] = slam.recoveries();
    state.counters["degenerate"] = slam.degenerate_frames();
    state.counters["rpe_max_deg"] = e.rpe_rot_max_deg;
    state.counters["fps"] = timed / wall_s;
    for (const auto& [stage, ms] : slam.stage_statistics().medians_ms()) state.counters[stage + "_ms"] = ms;
    report_agreement(state, seq, {{"gt", &gt}, {"semap", &est}, {"open3d", &open3d}});
  }
}

}  // namespace
}  // namespace semap::bench

int main(int argc, char** argv) {
  using namespace semap::bench;
  // Ours first, then Google Benchmark's --benchmark_* flags.
  auto split = split_arguments(argc, argv);
  try {
    semap::cli::Args args("bench_slam", "[OPTIONS] [--config FILE] [--benchmark_filter=REGEX ...]", split.ours, "");
    options() = read_slam_bench_options(args);
    if (args.help_requested()) {
      std::cout << args.help() << "Google Benchmark's --benchmark_* flags are passed on to it.\n";
      return 0;
    }
    args.finish();
  } catch (const semap::cli::UsageError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  int benchmark_argc = int(split.benchmark.size());
  benchmark::Initialize(&benchmark_argc, split.benchmark.data());
  if (benchmark::ReportUnrecognizedArguments(benchmark_argc, split.benchmark.data())) return 2;
  const SequenceOptions& sequence = options().sequence;
  static auto synthetic = synthetic_handheld(frame_limit(300), sequence);
  benchmark::RegisterBenchmark("slam/synthetic-handheld", [](benchmark::State& s) { run_sequence(s, *synthetic); })
      ->Iterations(1)->Unit(benchmark::kSecond);
  static auto room = synthetic_room(frame_limit(300), options().room_seed);
  benchmark::RegisterBenchmark("slam/synth-room", [](benchmark::State& s) { run_sequence(s, *room); })
      ->Iterations(1)->Unit(benchmark::kSecond);
  // The real sequences: 7-Scenes (KinectFusion's poses as ground truth, a reported figure) and
  // TUM fr1/rpy (motion capture, the tracking target).
  static std::vector<std::unique_ptr<Sequence>> real;
  for (const auto& [folder, frames] : {std::pair<const char*, std::size_t>{"7scenes-a", 600}, {"tum-fr1-rpy", 300}}) {
    const auto dir = data_dir() / folder;
    if (!std::filesystem::is_directory(dir)) {
      std::cerr << folder << " not found under " << data_dir() << " (set SEMAP_DATA): skipped\n";
      continue;
    }
    Sequence* seq = real.emplace_back(open_tum_layout(dir, frame_limit(frames), sequence)).get();
    benchmark::RegisterBenchmark((std::string("slam/") + folder).c_str(),
                                 [seq](benchmark::State& s) { run_sequence(s, *seq); })
        ->Iterations(1)->Unit(benchmark::kSecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::cout << "device: " << context().info().name << "\n";
  std::ostream* out = &std::cout;
  std::ofstream file;
  if (options().json) {
    file.open(*options().json);
    out = &file;
  }
  *out << "{\n  \"device\": \"" << context().info().name << "\"";
  for (const auto& [seq, fig] : figures()) {
    *out << ",\n  \"" << seq << "\": {";
    bool first = true;
    for (const auto& [k, v] : fig) {
      *out << (first ? "" : ", ") << "\"" << k << "\": ";
      if (std::isfinite(v)) *out << v;
      else *out << "null";  // JSON has no NaN (fps of a run shorter than its warm-up)
      first = false;
    }
    *out << "}";
  }
  *out << "\n}\n";
  return 0;
}
