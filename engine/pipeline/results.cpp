#include "pipeline/results.hpp"

#include "export/ply.hpp"
#include "export/semantic_ply.hpp"
#include "export/stats_json.hpp"
#include "pipeline/map_views.hpp"

namespace semap::pipeline {

exporter::RunStats write_results(exporter::OutputFolder& folder, Runner& runner, const ResultsOptions& options) {
  const std::filesystem::path& dir = folder.dir();
  std::vector<std::string> outputs, write_errors;
  const auto attempt = [&](const std::string& what, const auto& write) {
    try {
      write();
    } catch (const exporter::WriteError& e) {
      write_errors.push_back(e.what());
      runner.warn(e.what());
    } catch (const std::exception& e) {
      write_errors.push_back("could not write " + what + ": " + e.what());
      runner.warn("could not write " + what + ": " + e.what());
    }
  };
  const auto written = [&](const std::filesystem::path& file) {
    outputs.push_back(file.lexically_relative(dir).generic_string());
  };

  attempt("trajectory.txt", [&] {
    exporter::write_tum_trajectory(folder.file("trajectory.txt"), runner.trajectory());
    written(dir / "trajectory.txt");
  });

  Pipeline* pipeline = runner.pipeline();
  if (pipeline && !runner.device_usable() && (options.maps || options.views))
    runner.warn("the device is unusable: the maps and pictures cannot be read back and are not written");
  if (pipeline && runner.device_usable()) {
    semantic::SurfelSemantics map;
    bool have_map = false;
    attempt("the map (download from the device)", [&] {
      map = pipeline->surfel_semantics();
      have_map = true;
    });
    if (options.maps && have_map) {
      const exporter::LabelledSurfels labelled{map.surfels, map.labels, map.classes, map.confidence};
      attempt("semantic_map.ply", [&] {
        exporter::write_labelled_ply(folder.file("semantic_map.ply"), labelled, exporter::PlyColouring::by_class);
        written(dir / "semantic_map.ply");
      });
      attempt("segment_map.ply", [&] {
        exporter::write_labelled_ply(folder.file("segment_map.ply"), labelled, exporter::PlyColouring::by_label);
        written(dir / "segment_map.ply");
      });
      attempt("map.ply", [&] {
        exporter::write_surfel_ply(folder.file("map.ply"), map.surfels);
        written(dir / "map.ply");
      });
    }
    if (options.views && have_map && !runner.poses().empty()) {
      const MapViewOptions readable{readable_scale(pipeline->size()), true};
      attempt("the views from the last pose", [&] {
        for (const auto& f : write_map_views(folder, "", "final", *pipeline, map, runner.poses().back(), readable))
          written(f);
      });
      attempt("the overview pictures", [&] {
        const auto pose = overview_pose(*pipeline, runner.poses(), map.surfels);
        for (const auto& f : write_map_views(folder, "", "overview", *pipeline, map, pose, readable)) written(f);
      });
      if (is_frame_colour(options.last_rgb, pipeline->size()))
        attempt("frame_final.png", [&] {
          written(write_frame_labels(folder, "", "final", *pipeline, options.last_rgb, runner.poses().back()));
        });
    }
  }

  exporter::RunStats stats = runner.stats();
  outputs.push_back("stats.json");
  stats.outputs = outputs;
  stats.write_errors = write_errors;
  // A failure here is the caller's error.
  exporter::write_stats_json(folder.file("stats.json"), stats, [&](const std::string& m) { runner.warn(m); });
  return stats;
}

exporter::RunStats write_results(const std::filesystem::path& dir, Runner& runner, const ResultsOptions& options) {
  exporter::OutputFolder folder(dir);
  return write_results(folder, runner, options);
}

void write_running_stats(exporter::OutputFolder& folder, const Runner& runner) {
  exporter::RunStats stats = runner.stats();
  stats.stop_reason = "running";
  stats.outputs = {"stats.json"};
  exporter::write_stats_json(folder.file("stats.json"), stats);
}

}  // namespace semap::pipeline
