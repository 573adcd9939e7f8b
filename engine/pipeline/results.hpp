// A run's results folder (`semap run`, `semap eval --results`):
//   semantic_map.ply   surfels coloured by class (DESIGN.md palette) with label, class, confidence
//   segment_map.ply    the same surfels coloured by segment label (hashed colours)
//   map.ply            the surfels in their own colour (position, normal, radius, confidence)
//   trajectory.txt     the estimated camera poses, TUM format
//   {semantic,segments,colour}_final.png     the map seen from the last pose
//   {semantic,segments,colour}_overview.png  the map seen from export/overview_pose.hpp's pose
//   (both at readable_scale: 960×720 for a 320×240 run; the semantic ones with a class legend)
//   frame_final.png    the last frame, the network's labels and the map's (pipeline/map_views.hpp)
//   stats.json         export/stats_json.hpp (written last, listing what was written)
// Every file is written on its own and atomically (export/output_file.hpp): one that fails is
// listed in stats.json's write_errors ("completed": false) and the others are still written;
// after device loss only the host-side files (trajectory, stats) are. The folder never mixes
// two runs: the earlier run's files are removed when the OutputFolder is opened.
#pragma once

#include "export/output_file.hpp"
#include "pipeline/runner.hpp"

#include <opencv2/core.hpp>

#include <filesystem>

namespace semap::pipeline {

struct ResultsOptions {
  bool maps = true;   // the PLY files
  bool views = true;  // the PNG pictures
  cv::Mat last_rgb;   // the last frame's colour image (CV_8UC3 RGB), for frame_final.png; empty: none
};

// Returns the stats as written to stats.json (write_errors lists what failed; a failure to
// write stats.json itself throws exporter::WriteError).
exporter::RunStats write_results(exporter::OutputFolder& folder, Runner& runner, const ResultsOptions& options = {});
// The same into `dir`, opened as an OutputFolder here (the earlier run's files removed).
exporter::RunStats write_results(const std::filesystem::path& dir, Runner& runner, const ResultsOptions& options = {});
// stats.json of a run that has not finished ("completed": false, stop_reason "running"): what a
// results folder says while the run goes on, and after a SIGKILL.
void write_running_stats(exporter::OutputFolder& folder, const Runner& runner);

}  // namespace semap::pipeline
