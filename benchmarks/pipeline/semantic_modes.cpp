// The paper's Table 1 on the project's own held-out synthetic rooms: the four semantic modes
// (segment = the method, geometric = "Ours-Geometric-Only", surfel = SemanticFusion-style
// per-surfel fusion, frame = the CNN alone) run through the whole pipeline with the shipped
// model, evaluated as DESIGN.md's protocol says (the map's class at each labelled frame's pose
// right after processing it; ground truth 0 ignored; no prediction counts as wrong). Also the
// memory figure's data (class-probability bytes per frame, segment-wise vs per-surfel) and the
// Table 3 stage medians; frames/s is the wall clock of Pipeline::process after the warm-up (the
// evaluation renders and the memory log are left out). Run:
//   build/benchmarks/semantic_modes --seeds 101,102 --frames 150 --eval-every 10 --out results/modes
// Rooms come from `--seeds` (sequence seeds); the training set (tools/train) uses rooms derived
// from its own seed, so these rooms are held out.
#include "base/classes.hpp"
#include "io/synth_source.hpp"
#include "options/environment.hpp"
#include "pipeline/runner.hpp"
#include "semantic/semantic_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace semap;

struct Options {
  std::vector<std::uint64_t> seeds = {101, 102};
  std::size_t frames = 150;
  std::size_t eval_every = 10;
  std::vector<semantic::FusionMode> modes = {semantic::FusionMode::segment, semantic::FusionMode::geometric,
                                             semantic::FusionMode::surfel, semantic::FusionMode::frame};
  std::filesystem::path out = "results/semantic_modes";
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string p; std::getline(in, p, ',');) parts.push_back(p);
  return parts;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--seeds") {
      o.seeds.clear();
      for (const auto& p : split(value)) o.seeds.push_back(std::stoull(p));
    } else if (key == "--frames") {
      o.frames = std::stoul(value);
    } else if (key == "--eval-every") {
      o.eval_every = std::max<std::size_t>(1, std::stoul(value));
    } else if (key == "--modes") {
      o.modes.clear();
      for (const auto& p : split(value)) o.modes.push_back(semantic::parse_mode(p));
    } else if (key == "--out") {
      o.out = value;
    } else {
      throw std::invalid_argument("unknown option " + key +
                                  " (--seeds A,B --frames N --eval-every K --modes segment,... --out DIR)");
    }
  }
  return o;
}

struct ModeResult {
  semantic::SemanticMetrics metrics{14};
  std::map<std::string, std::vector<double>> stage_ms;  // per room medians
  double fps = 0;
  std::size_t frames = 0;
  std::uint32_t labels = 0, surfels = 0;
  std::size_t prob_segment = 0, prob_surfel = 0;
};

void run_room(semantic::FusionMode mode, std::uint64_t seed, const Options& o, ModeResult& result,
              std::ofstream& memory_csv) {
  io::SynthOptions so;
  so.seed = seed;
  so.frames = o.frames;
  io::SyntheticSource source(so);
  gpu::Context& ctx = *[] {
    static gpu::Context c{cli::default_context_config()};
    return &c;
  }();
  // The run and the evaluation protocol are the engine's (pipeline::Runner, SemanticEvaluation),
  // as `semap run` and `semap eval` use them; this only adds the per-frame memory log.
  pipeline::RunnerConfig config;
  config.pipeline.semantic.fusion.mode = mode;
  config.eval_every = o.eval_every;
  pipeline::Runner runner(ctx, source, config);
  runner.on_frame = [&](pipeline::Pipeline& pipe, const io::Frame& frame, const pipeline::FrameReport&) {
    const auto& sem = pipe.semantic();
    const std::uint32_t surfels = pipe.slam().map().counts().surfels;
    memory_csv << semantic::mode_name(mode) << "," << seed << "," << frame.index << "," << surfels << ","
               << sem.counts().labels << "," << sem.fusion().segment_prob_bytes() << ","
               << semantic::per_surfel_prob_bytes(surfels, sem.classes()) << "\n";
  };
  if (runner.run() != pipeline::StopReason::completed)
    throw std::runtime_error(std::string("room ") + std::to_string(seed) + ": " +
                             pipeline::stop_reason_name(runner.stop_reason()));
  const exporter::RunStats stats = runner.stats();
  result.metrics.merge(runner.evaluation().metrics());
  result.fps += stats.fps;  // averaged over rooms below
  result.frames += stats.frames;
  result.labels = stats.labels;
  result.surfels = stats.surfels;
  result.prob_segment = stats.prob_bytes_segment;
  result.prob_surfel = stats.prob_bytes_surfel;
  for (const auto& [stage, ms] : stats.stages_ms) result.stage_ms[stage].push_back(ms);
  std::fprintf(stderr, "  %s seed %llu: %zu frames, %.2f frames/s, %u surfels, %u labels, tracking failures %u\n",
               semantic::mode_name(mode), static_cast<unsigned long long>(seed), stats.frames, stats.fps,
               result.surfels, result.labels, stats.tracking_failures);
}

std::string pct(double v) {
  if (std::isnan(v)) return "–";
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::filesystem::create_directories(o.out);
    std::ofstream memory_csv(o.out / "memory.csv");
    memory_csv << "mode,seed,frame,surfels,labels,prob_bytes_segment,prob_bytes_surfel\n";
    std::vector<ModeResult> results(o.modes.size());
    for (std::size_t m = 0; m < o.modes.size(); ++m)
      for (const auto seed : o.seeds) run_room(o.modes[m], seed, o, results[m], memory_csv);

    std::ostringstream table;
    table << "| mode |";
    for (int c = 1; c < 14; ++c) table << " " << class_names[c] << " |";
    table << " class avg | pixel avg | mIoU | coverage |\n|---|";
    for (int c = 1; c < 18; ++c) table << "---|";
    table << "\n";
    for (std::size_t m = 0; m < o.modes.size(); ++m) {
      const auto s = results[m].metrics.summary();
      table << "| " << semantic::mode_name(o.modes[m]) << " |";
      for (int c = 1; c < 14; ++c) table << " " << pct(s.per_class_acc[c]) << " |";
      table << " " << pct(s.class_acc) << " | " << pct(s.pixel_acc) << " | " << pct(s.miou) << " | " << pct(s.coverage)
            << " |\n";
    }
    table << "\nStage medians (ms, mean over rooms of the per-room median), frames/s and memory at the end:\n\n";
    for (std::size_t m = 0; m < o.modes.size(); ++m) {
      table << "- " << semantic::mode_name(o.modes[m]) << ": " << std::fixed;
      table.precision(2);
      table << results[m].fps / double(o.seeds.size()) << " frames/s;";
      for (const auto& [stage, v] : results[m].stage_ms) {
        double sum = 0;
        for (double x : v) sum += x;
        table << " " << stage << " " << sum / double(v.size()) << ";";
      }
      table << " last room: " << results[m].surfels << " surfels, " << results[m].labels << " labels, "
            << results[m].prob_segment << " B segment-wise vs " << results[m].prob_surfel << " B per-surfel\n";
    }
    std::cout << table.str();
    std::ofstream(o.out / "table.md") << table.str();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "semantic_modes: " << e.what() << "\n";
    return 1;
  }
}
