// A run's results folder (`semap run`, `semap eval --results`):
//   semantic_map.ply   surfels coloured by class (DESIGN.md palette) with label, class, confidence
//   segment_map.ply    the same surfels coloured by segment label (hashed colours)
//   map.ply            the surfels in their own colour (position, normal, radius, confidence)
//   trajectory.txt     the estimated camera poses, TUM format
//   {semantic,segments,colour}_final.png     the map seen from the last pose
//   {semantic,segments,colour}_overview.png  the map seen from export/overview_pose.hpp's pose
//   stats.json         export/stats_json.hpp (written last, listing what was written)
// Every file is written on its own: one that fails becomes a warning and the others are still
// written; after device loss only the host-side files (trajectory, stats) are.
#pragma once

#include "pipeline/runner.hpp"

#include <filesystem>

namespace semap::pipeline {

struct ResultsOptions {
  bool maps = true;   // the PLY files
  bool views = true;  // the PNG pictures
};

// Returns the stats as written to stats.json.
exporter::RunStats write_results(const std::filesystem::path& dir, Runner& runner, const ResultsOptions& options = {});

}  // namespace semap::pipeline
