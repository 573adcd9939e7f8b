// `semap run [SEQUENCE | --openni [URI|FILE.oni]] [--out DIR] ...`: the whole pipeline (dense
// SLAM, the Low-Res Net, incremental segmentation and segment-wise fusion, every stage on every
// frame) over a sequence, writing the labelled map, pictures, trajectory and stats.json into a
// results folder (pipeline/results.hpp lists the files). Without arguments it maps the embedded
// default: a synthetic room rendered on the fly.
#include "options/args.hpp"
#include "pipeline/frame_log.hpp"
#include "pipeline/map_views.hpp"
#include "pipeline/results.hpp"
#include "semap/command.hpp"
#include "semap/session.hpp"

#include <cstdio>
#include <iostream>
#include <optional>

namespace {

using namespace semap;

constexpr const char* kUsage =
    "[SEQUENCE | --openni [URI|FILE.oni]] [--out DIR] [--mode M] [--frames N] [--start K] [--save-every K]\n"
    "       [--frame-log FILE] [--config FILE] [options]\n"
    "Writes into DIR: semantic_map.ply, segment_map.ply, map.ply, trajectory.txt (TUM), stats.json and\n"
    "{semantic,segments,colour}_{final,overview}.png (960x720 for a 320x240 run), frame_final.png (the last\n"
    "frame, the network's labels, the map's; views/ for --save-every). Options may also come\n"
    "from --config FILE (JSON or key = value lines; keys are the option names; the command line wins).\n"
    "Unreadable frames are skipped with a warning; Ctrl-C stops after the current frame, writes the\n"
    "results and exits with status 130. Exit status: 0 done, 1 error (results written when the run had\n"
    "started; a file that cannot be written is an error naming it), 2 usage, 3 stopped at once by a\n"
    "second signal (no half-written file; stats.json says \"completed\": false), 130/143 stopped by\n"
    "SIGINT/SIGTERM (results written).";

int run(std::span<const std::string> argv) {
  cli::Args args("run", kUsage, argv);
  if (const auto config = args.optional_text("config", "read options from this file (JSON or key = value lines)"))
    args.load_config(*config);
  cli::SessionOptions options = cli::read_session_options(args);
  const auto out = args.optional_text(
      "out", "results folder, created (default: results/run-default for the default room, results/NAME for a "
             "sequence NAME)");
  const long save_every = args.integer("save-every", 0, "also write the views from every K-th frame's pose to DIR/views (0: never)",
                                       0, 1L << 30);
  const bool no_views = args.flag("no-views", "write no PNG pictures");
  const auto frame_log_file = args.optional_text(
      "frame-log", "write one CSV row per frame to this file (tracked, surfels, labels, device and host memory, ms)");
  cli::read_input(args, options);
  if (args.help_requested()) {
    std::cout << args.help();
    return 0;
  }
  args.finish();
  cli::check_session_options("run", options);
  const std::filesystem::path dir = out ? std::filesystem::path(*out) : std::filesystem::path("results") / options.input_name();
  cli::check_writable("run", dir);

  cli::SessionHooks hooks;
  std::vector<std::string> view_errors;  // views/ pictures that could not be written
  cv::Mat last_rgb;                      // the last frame's colour, for frame_final.png
  std::optional<pipeline::FrameLog> frame_log;
  if (frame_log_file) frame_log.emplace(*frame_log_file);
  std::unique_ptr<exporter::OutputFolder> folder;
  hooks.before = [&](pipeline::Runner& runner, cli::ProgressLine& progress) {
    folder = cli::start_results(dir, runner, progress);
    const bool views = save_every > 0 && !no_views;
    if (no_views && !frame_log) return;
    runner.on_frame = [&, views, count = std::size_t{0}](pipeline::Pipeline& p, const io::Frame& frame,
                                                         const pipeline::FrameReport& report) mutable {
      if (frame_log) frame_log->add(p, report, runner.context().allocated_bytes());
      if (!no_views) frame.rgb.copyTo(last_rgb);  // for frame_final.png
      if (!views || ++count % std::size_t(save_every) != 0) return;
      char name[32];
      std::snprintf(name, sizeof name, "%06zu", frame.index);
      try {
        pipeline::write_map_views(*folder, "views", name, p, p.surfel_semantics(), report.pose);
        pipeline::write_frame_labels(*folder, "views", name, p, frame.rgb, report.pose, false);
      } catch (const exporter::WriteError& e) {
        runner.warn(e.what());
        view_errors.push_back(e.what());
      }
    };
  };
  hooks.after = [&](pipeline::Runner& runner, cli::ProgressLine& progress) {
    pipeline::ResultsOptions ro;
    ro.views = !no_views;
    ro.last_rgb = last_rgb;
    auto stats = pipeline::write_results(*folder, runner, ro);
    stats.write_errors.insert(stats.write_errors.begin(), view_errors.begin(), view_errors.end());
    progress.note(std::to_string(stats.frames) + " frames (" + stats.stop_reason + "), " +
                  std::to_string(stats.tracking_failures) + " tracking failures (" +
                  std::to_string(stats.tracking_recoveries) + " frames recovered), " + std::to_string(stats.surfels) +
                  " surfels, " + std::to_string(stats.labels) + " labels -> " + dir.string());
    if (stats.semantic)
      progress.note("semantic (" + std::to_string(stats.semantic->frames) + " frames): pixel avg " +
                    cli::percent(stats.semantic->pixel_acc) + ", class avg " + cli::percent(stats.semantic->class_acc) +
                    ", mIoU " + cli::percent(stats.semantic->miou) + ", coverage " + cli::percent(stats.semantic->coverage));
    for (const auto& f : stats.outputs) std::cout << (dir / f).string() << "\n";
    return cli::write_errors_status(stats, progress);
  };
  return cli::run_session("run", options, hooks);
}

SEMAP_COMMAND(run, "run",
              "the whole pipeline over a sequence (default: a synthetic room): labelled map, views, trajectory, stats",
              run);

}  // namespace
