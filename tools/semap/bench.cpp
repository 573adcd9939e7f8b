// `semap bench [SEQUENCE] [--frames N]`: a short end-to-end timing run (default: 30 frames of the
// default synthetic room): every stage on every frame, as `semap run`, without writing a map.
// Prints the median GPU ms per stage (the rows of the paper's Table 3 first) and frames per
// second after the warm-up; --json FILE writes them with the stats.json keys.
// --table3 prints the stages beside the paper's Table 3 (GTX 1080); --roofline times every
// dispatch and prints, per kernel of a frame, its bytes, flops, rates and their ratios to the
// device's copy bandwidth and matrix-product rate measured in the same run (the JSON gets a
// "roofline" key). Per-dispatch timestamps add a little time: fps is measured either way.
#include "export/output_file.hpp"
#include "export/stats_json.hpp"
#include "gpu/dispatch_profile.hpp"
#include "options/args.hpp"
#include "semap/command.hpp"
#include "semap/roofline.hpp"
#include "semap/session.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

namespace {

using namespace semap;

// The paper's Table 3 rows in its order, then SLAM's stages; others follow alphabetically.
constexpr const char* kStageOrder[] = {"cnn",           "geometric edge map", "segmentation improvement",
                                       "map update",    "rendered label map", "probability fusion",
                                       "preprocess",    "tracking",           "fusion",
                                       "rendering",     "label propagation (host)"};

std::string table(const exporter::RunStats& s) {
  std::vector<std::pair<std::string, double>> rows;
  for (const char* name : kStageOrder)
    if (const auto it = s.stages_ms.find(name); it != s.stages_ms.end()) rows.emplace_back(it->first, it->second);
  for (const auto& [name, ms] : s.stages_ms)
    if (std::find(std::begin(kStageOrder), std::end(kStageOrder), name) == std::end(kStageOrder)) rows.emplace_back(name, ms);
  std::string out = "stage                        median ms\n";
  char line[96];
  for (const auto& [name, ms] : rows) {
    std::snprintf(line, sizeof line, "%-28s %9.2f\n", name.c_str(), ms);
    out += line;
  }
  std::snprintf(line, sizeof line, "%-28s %9.2f  (%zu timed frames, Pipeline::process wall clock)\n", "end-to-end fps",
                s.fps, s.timed_frames);
  out += line;
  return out;
}

// The paper's Table 3 (GTX 1080, 320x240): its rows, its ms, and semap's stages that make each.
struct PaperRow {
  const char* name;
  double ms;
  std::vector<const char*> stages;
};
const std::vector<PaperRow>& paper_table3() {
  static const std::vector<PaperRow> rows{
      {"SLAM *", 8.13, {"preprocess", "tracking", "fusion", "rendering"}},
      {"geometric edge map B^g *", 1.04, {"geometric edge map"}},
      {"segmentation improvement", 0.39, {"segmentation improvement"}},
      {"update the geometric 3D map", 8.74, {"map update", "label propagation (host)"}},
      {"Low-Res CNN **", 19.32, {"cnn"}},
      {"rendered segmentation map L", 2.52, {"rendered label map"}},
      {"probability fusion", 1.37, {"probability fusion"}},
  };
  return rows;
}

double sum_of(const exporter::RunStats& s, const std::vector<const char*>& stages) {
  double ms = 0;
  for (const char* name : stages)
    if (const auto it = s.stages_ms.find(name); it != s.stages_ms.end() && std::isfinite(it->second)) ms += it->second;
  return ms;
}

std::string table3(const exporter::RunStats& s) {
  std::string out = "paper Table 3 (GTX 1080)         paper ms   semap ms  ratio  semap stages\n";
  char line[256];
  double paper_total = 0, ours_total = 0;
  for (const auto& row : paper_table3()) {
    const double ours = sum_of(s, row.stages);
    paper_total += row.ms;
    ours_total += ours;
    std::string names;
    for (const char* n : row.stages) names += (names.empty() ? "" : " + ") + std::string(n);
    std::snprintf(line, sizeof line, "%-32s %8.2f %10.2f %6.1fx  %s\n", row.name, row.ms, ours, ours / row.ms,
                  names.c_str());
    out += line;
  }
  std::snprintf(line, sizeof line, "%-32s %8.2f %10.2f %6.1fx  (sum of the rows; * and ** run concurrently in both)\n",
                "total", 32.34, ours_total, ours_total / 32.34);
  out += line;
  std::snprintf(line, sizeof line, "%-32s %8.1f %10.2f %6.1fx  (end to end)\n", "frames/s", 30.9, s.fps,
                s.fps > 0 ? 30.9 / s.fps : 0.0);
  out += line;
  (void)paper_total;
  return out;
}

nlohmann::json table3_json(const exporter::RunStats& s) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : paper_table3())
    rows.push_back({{"row", row.name}, {"paper_ms", row.ms}, {"semap_ms", sum_of(s, row.stages)}, {"stages", row.stages}});
  return rows;
}

int bench(std::span<const std::string> argv) {
  cli::Args args("bench", "[SEQUENCE] [--frames N] [--warmup W] [--mode M] [--json FILE] [options]", argv);
  if (const auto config = args.optional_text("config", "read options from this file (JSON or key = value lines)"))
    args.load_config(*config);
  cli::SessionDefaults defaults;
  defaults.eval_every = 0;  // timing only
  cli::SessionOptions options = cli::read_session_options(args, defaults);
  const auto json = args.optional_text("json", "write the figures (stats.json keys) to this file");
  const bool with_roofline =
      args.flag("roofline", "time every dispatch: per kernel bytes, flops, GB/s, GFLOP/s and ratios to this device's "
                            "copy bandwidth and matrix-product rate, measured in the same run");
  const bool with_table3 = args.flag("table3", "print the stages beside the paper's Table 3");
  cli::read_input(args, options);
  if (args.help_requested()) {
    std::cout << args.help() << "  (--frames defaults to 30 here)\n";
    return 0;
  }
  args.finish();
  cli::check_session_options("bench", options);
  if (options.frames == 0) options.frames = 30;
  if (std::size_t(options.frames) <= options.runner.pipeline.slam.warmup_frames)
    throw cli::UsageError("bench: --frames " + std::to_string(options.frames) + " leaves no frame after --warmup " +
                          std::to_string(options.runner.pipeline.slam.warmup_frames));

  gpu::DispatchProfile profile(options.runner.pipeline.slam.warmup_frames);
  cli::SessionHooks hooks;
  cli::DevicePeaks peaks_before;
  if (with_roofline)
    hooks.before = [&](pipeline::Runner& runner, cli::ProgressLine&) {
      // The ceilings are measured before and after the frames and the better of each kept: on a
      // shared machine the load changes during a run, and a ceiling is what the device reached.
      peaks_before = cli::measure_peaks(runner.context());
      runner.context().set_dispatch_profile(&profile);
      runner.on_frame = [&](pipeline::Pipeline&, const io::Frame&, const pipeline::FrameReport&) { profile.end_frame(); };
    };
  hooks.after = [&](pipeline::Runner& runner, cli::ProgressLine& progress) {
    const auto stats = runner.stats();
    std::cout << stats.source << " on " << stats.device << ", mode " << stats.mode << ": " << stats.frames
              << " frames, " << stats.surfels << " surfels, " << stats.labels << " labels, " << stats.tracking_failures
              << " tracking failures\n"
              << table(stats);
    if (with_table3) std::cout << "\n" << table3(stats);
    nlohmann::json extra = nlohmann::json::object();
    if (with_table3) extra["table3"] = table3_json(stats);
    if (with_roofline) {
      runner.context().set_dispatch_profile(nullptr);
      const auto peaks = cli::better_peaks(cli::measure_peaks(runner.context()), peaks_before);
      const auto rows = cli::roofline(profile.kernels(), peaks);
      std::cout << "\n" << cli::roofline_table(rows, peaks, profile.frames());
      extra["roofline"] = cli::roofline_json(rows, peaks, profile.frames());
    }
    if (json) {
      if (extra.empty()) {
        exporter::write_stats_json(*json, stats, [&](const std::string& m) { progress.warn(m); });
      } else {
        std::vector<std::string> nonfinite;
        auto doc = nlohmann::json::parse(exporter::stats_json(stats, &nonfinite));
        for (const auto& key : nonfinite) progress.warn(*json + ": " + key + " is not a finite number: written as null");
        doc.update(extra);
        exporter::write_file_atomic(*json, doc.dump(2) + "\n");
      }
    }
    return 0;
  };
  return cli::run_session("bench", options, hooks);
}

SEMAP_COMMAND(bench, "bench", "short end-to-end timing run: median GPU ms per stage and frames per second", bench);

}  // namespace
