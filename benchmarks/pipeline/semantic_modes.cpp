// The paper's Table 1 on the project's own held-out synthetic rooms: the four semantic modes
// (segment = the method, geometric = "Ours-Geometric-Only", surfel = SemanticFusion-style
// per-surfel fusion, frame = the CNN alone) through the whole pipeline with the shipped model,
// evaluated as DESIGN.md's protocol says: the map's class at each evaluated frame's pose right
// after processing it, ground truth 0 ignored. Where the map has no surface the view shows that
// frame's network class (semantic/class_view.hpp), so every mode is scored on all labelled
// pixels; the pixels the map labelled are scored again on their own ("on map"), and coverage
// is their share.
//
// Per room, one pass runs per segment-wise mode (segment, geometric: their labels live in the
// surfels, so each needs its own map). The first pass also drives the per-surfel fusion as a
// second semantic stage on the same SLAM map and CNN output, and scores the frame mode from the
// same network output, so the modes compare on one trajectory and one set of network outputs.
// The network runs in the first pass only: the later passes take its outputs of the same frames
// (pipeline::NetworkOutput), which are the same, and skip the network's cost.
// Each room's confusion matrices go to OUT/rooms/SEED.json as soon as the room is done; a rerun
// reuses them (--fresh starts over), so an interrupted benchmark resumes. The tables give, per
// mode, the mean and spread over rooms of pixel average, class average and mIoU, and the
// per-class accuracy averaged over the rooms that show the class. Run:
//   build/benchmarks/semantic_modes --seeds 7001-7010 --frames 300 --eval-every 10 --out results/modes
// Rooms 101–103 and 7001–7020 are reserved: tools/train refuses any training frame from them.
#include "base/classes.hpp"
#include "io/synth_source.hpp"
#include "options/args.hpp"
#include "options/environment.hpp"
#include "pipeline/runner.hpp"
#include "semantic/semantic_metrics.hpp"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace semap;
using Json = nlohmann::ordered_json;
using semantic::FusionMode;

struct Options {
  std::vector<std::uint64_t> seeds;
  std::size_t frames = 300;
  std::size_t eval_every = 10;
  std::size_t memory_frames = 0;  // the first pass runs on to this frame for the memory figure (≥ frames)
  std::vector<FusionMode> modes;
  std::filesystem::path out;
  bool gt_poses = false, fresh = false, dump = false;
  float edge_confidence = segment::SemanticEdgeConfig{}.min_confidence;
  float merge_veto_gamma = semantic::FusionConfig{}.merge_veto_gamma;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string p; std::getline(in, p, ',');)
    if (!p.empty()) parts.push_back(p);
  return parts;
}

// "7001-7010,101" → 7001 … 7010, 101.
std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  for (const auto& part : split(text)) {
    const auto dash = part.find('-');
    const std::uint64_t a = std::stoull(part.substr(0, dash));
    const std::uint64_t b = dash == std::string::npos ? a : std::stoull(part.substr(dash + 1));
    if (b < a || b - a > 1000) throw cli::UsageError("--seeds: bad range '" + part + "'");
    for (std::uint64_t s = a; s <= b; ++s) seeds.push_back(s);
  }
  if (seeds.empty()) throw cli::UsageError("--seeds: no seeds in '" + text + "'");
  return seeds;
}

Options parse(int argc, char** argv) {
  const std::vector<std::string> argv_s(argv + 1, argv + argc);
  cli::Args args("semantic_modes", "semantic_modes [--seeds 7001-7010] [--frames N] [--eval-every K] [--out DIR]",
                 argv_s, "");
  Options o;
  o.seeds = parse_seeds(args.text("seeds", "7001-7010", "rooms (synthetic sequence seeds): A-B ranges and single seeds"));
  o.frames = std::size_t(args.integer("frames", 300, "frames per room", 1, 100000));
  o.eval_every = std::size_t(args.integer("eval-every", 10, "evaluate every K-th frame", 1, 100000));
  o.memory_frames = std::size_t(args.integer(
      "memory-frames", 0,
      "the first pass runs on to this frame, unevaluated, for the class-probability storage there (0: --frames)", 0,
      100000));
  for (const auto& m : split(args.text("modes", "segment,geometric,surfel,frame", "semantic modes to compare")))
    o.modes.push_back(semantic::parse_mode(m));
  o.out = args.text("out", "results/semantic_modes", "results folder (rooms/SEED.json, table.md, summary.json)");
  o.edge_confidence = float(args.real("semantic-edge-confidence", o.edge_confidence,
                                      "a semantic edge needs the network this sure of both sides (0: eq. 4)", 0.0, 1.0));
  o.merge_veto_gamma = float(args.real("merge-veto-gamma", o.merge_veto_gamma,
                                       "refuse merging two labels settled (this confidence) on different classes (0: never)",
                                       0.0, 1e6));
  if (o.memory_frames == 0) o.memory_frames = o.frames;
  if (o.memory_frames < o.frames)
    throw cli::UsageError("--memory-frames: " + std::to_string(o.memory_frames) + " is before --frames " +
                          std::to_string(o.frames));
  o.gt_poses = args.flag("gt-poses", "fuse at the ground-truth poses instead of tracking");
  o.fresh = args.flag("fresh", "ignore rooms already in OUT/rooms and run them again");
  o.dump = args.flag("dump", "write each evaluated frame's class maps as PNGs under OUT/dump/SEED (for analysis)");
  if (args.help_requested()) {
    std::cout << args.help();
    std::exit(0);
  }
  args.finish();
  return o;
}

bool segment_wise(FusionMode m) { return m == FusionMode::segment || m == FusionMode::geometric; }

// The passes of one room: each segment-wise mode has a pass of its own; the per-surfel and frame
// modes ride along the first pass (or, without a segment-wise mode, surfel leads it).
struct Pass {
  FusionMode primary;
  bool with_surfel = false, with_frame = false;
};

std::vector<Pass> plan(const std::vector<FusionMode>& modes) {
  std::vector<Pass> passes;
  for (const auto m : modes)
    if (segment_wise(m)) passes.push_back({m});
  const bool surfel = std::count(modes.begin(), modes.end(), FusionMode::surfel) > 0;
  const bool frame = std::count(modes.begin(), modes.end(), FusionMode::frame) > 0;
  if (passes.empty()) passes.push_back({surfel ? FusionMode::surfel : FusionMode::frame});
  if (passes.front().primary != FusionMode::surfel) passes.front().with_surfel = surfel;
  if (passes.front().primary != FusionMode::frame) passes.front().with_frame = frame;
  return passes;
}

struct RoomMode {
  pipeline::SemanticEvaluation eval{1, std::uint32_t(class_count)};
};

Json confusion_json(const semantic::SemanticMetrics& m) { return Json(m.confusion()); }

semantic::SemanticMetrics metrics_from(const Json& j, std::uint64_t frames) {
  return semantic::SemanticMetrics(std::uint32_t(class_count), j.get<std::vector<std::uint64_t>>(), frames);
}

void dump_view(const std::filesystem::path& dir, const std::string& name, const io::Frame& frame,
               const semantic::ClassView& view) {
  std::filesystem::create_directories(dir);
  const int w = frame.labels.cols, h = frame.labels.rows;
  char stem[64];
  std::snprintf(stem, sizeof stem, "%06zu", frame.index);
  cv::imwrite((dir / (name + "_" + stem + ".png")).string(),
              cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(view.classes.data())));
  std::vector<std::uint8_t> source(view.source.size());
  for (std::size_t i = 0; i < source.size(); ++i) source[i] = std::uint8_t(view.source[i]);
  cv::imwrite((dir / (name + "_source_" + stem + ".png")).string(), cv::Mat(h, w, CV_8UC1, source.data()));
  if (!std::filesystem::exists(dir / (std::string("truth_") + stem + ".png")))
    cv::imwrite((dir / (std::string("truth_") + stem + ".png")).string(), frame.labels);
}

// The map's segment label per pixel as a 16-bit PNG (labels < 65535; 65535 where none), for the
// segmentation's share of the errors (tools/plots/label_oracle.py).
void dump_labels(const std::filesystem::path& dir, const std::string& name, const io::Frame& frame,
                 const std::vector<std::uint32_t>& labels) {
  const int w = frame.labels.cols, h = frame.labels.rows;
  cv::Mat out(h, w, CV_16UC1);
  for (int i = 0; i < w * h; ++i) out.ptr<std::uint16_t>()[i] = std::uint16_t(std::min<std::uint32_t>(labels[std::size_t(i)], 65535u));
  char stem[64];
  std::snprintf(stem, sizeof stem, "%06zu", frame.index);
  cv::imwrite((dir / (name + "_labels_" + stem + ".png")).string(), out);
}

// Runs every pass of one room; returns its record (confusion matrices per mode, timings).
Json run_room(std::uint64_t seed, const Options& o, gpu::Context& ctx) {
  Json room{{"seed", seed},
            {"frames", o.frames},
            {"eval_every", o.eval_every},
            {"memory_frames", o.memory_frames},
            {"gt_poses", o.gt_poses},
            {"semantic_edge_confidence", o.edge_confidence},
            {"merge_veto_gamma", o.merge_veto_gamma}};
  Json modes = Json::object(), passes = Json::array();
  // The first pass's network outputs, per frame, for the later passes (the same frames give the
  // same outputs: the network runs once per room); kept only when a later pass will read them.
  const std::vector<Pass> room_passes = plan(o.modes);
  std::map<std::size_t, pipeline::NetworkOutput> network_outputs;
  for (std::size_t pass_index = 0; pass_index < room_passes.size(); ++pass_index) {
    const Pass& pass = room_passes[pass_index];
    const bool keep_network = pass_index == 0 && room_passes.size() > 1;
    io::SynthOptions so;
    so.seed = seed;
    // The first pass may run on past the evaluated frames (--memory-frames): unevaluated, without
    // the ride-along stages, for the storage figure at its end.
    so.frames = pass_index == 0 ? o.memory_frames : o.frames;
    io::SyntheticSource source(so);
    pipeline::RunnerConfig config;
    config.pipeline.semantic.fusion.mode = pass.primary;
    config.eval_every = o.eval_every;
    config.eval_until = o.frames;
    config.gt_poses = o.gt_poses;
    config.pipeline.semantic.semantic_edge_confidence = o.edge_confidence;
    config.pipeline.semantic.fusion.merge_veto_gamma = o.merge_veto_gamma;
    pipeline::Runner runner(ctx, source, config);
    // The comparison stages, driven beside the pipeline on its map and network output.
    std::optional<pipeline::SemanticStage> surfel_stage;
    pipeline::SemanticEvaluation surfel_eval(o.eval_every, std::uint32_t(class_count), o.frames),
        frame_eval(o.eval_every, std::uint32_t(class_count), o.frames);
    // The storage after every frame of a segment-wise pass, rows of [frame, surfels, labels, segment-wise
    // bytes, per-surfel bytes] (the storage table, OUT/memory.csv, tools/plots/plot_memory.py).
    Json memory = Json::array();
    std::exception_ptr failure;
    const auto dump_dir = o.out / "dump" / std::to_string(seed);
    if (pass_index > 0)
      runner.given_network = [&](const io::Frame& f) -> const pipeline::NetworkOutput* {
        const auto it = network_outputs.find(f.index);
        return it == network_outputs.end() ? nullptr : &it->second;
      };
    runner.on_frame = [&](pipeline::Pipeline& pipe, const io::Frame& frame, const pipeline::FrameReport& report) {
      try {
        if (segment_wise(pass.primary)) {
          const std::uint32_t surfels = pipe.slam().map().counts().surfels;
          memory.push_back({frame.index + 1, surfels, pipe.semantic().counts().labels,
                            pipe.semantic().fusion().segment_prob_bytes(),
                            semantic::per_surfel_prob_bytes(surfels, pipe.semantic().classes())});
        }
        if (frame.index >= o.frames) return;
        if (keep_network) network_outputs[frame.index] = pipe.network_output();
        const glm::mat4 w2c = glm::inverse(slam::to_glm(report.pose));
        if (pass.with_surfel) {
          if (!surfel_stage) {
            pipeline::SemanticConfig sc = config.pipeline.semantic;
            sc.fusion.mode = FusionMode::surfel;
            sc.warmup_frames = config.pipeline.slam.warmup_frames;
            surfel_stage.emplace(ctx, pipe.size(), pipe.intrinsics(), pipe.semantic().classes(),
                                 config.pipeline.slam.map.capacity, sc);
          }
          surfel_stage->process(pipe.slam().preprocess().level(0), pipe.network().output(), pipe.network().labels(),
                                pipe.slam().map(), w2c, report.fused);
        }
        if (!surfel_eval.wants(frame)) return;
        if (o.dump) {
          dump_view(dump_dir, semantic::mode_name(pass.primary), frame, pipe.frame_view(report.pose));
          if (pipe.semantic().fusion().needs_segments()) dump_labels(dump_dir, semantic::mode_name(pass.primary), frame, pipe.label_map(report.pose));
        }
        if (surfel_stage) {
          const auto view = surfel_stage->frame_view(pipe.slam().map(), w2c);
          surfel_eval.add(view, frame);
          if (o.dump) dump_view(dump_dir, "surfel", frame, view);
        }
        if (pass.with_frame) {
          const auto cnn = pipe.semantic().network_classes();
          const semantic::ClassView view = semantic::with_network_fallback(cnn, cnn);
          frame_eval.add(view, frame);
          if (o.dump) dump_view(dump_dir, "frame", frame, view);
        }
      } catch (...) {
        if (!failure) failure = std::current_exception();
      }
    };
    if (runner.run() != pipeline::StopReason::completed)
      throw std::runtime_error("room " + std::to_string(seed) + ": " + pipeline::stop_reason_name(runner.stop_reason()));
    if (failure) std::rethrow_exception(failure);
    const exporter::RunStats stats = runner.stats();
    const auto record = [&](FusionMode m, const pipeline::SemanticEvaluation& e) {
      modes[semantic::mode_name(m)] = {{"frames", e.metrics().summary().frames},
                                       {"confusion", confusion_json(e.metrics())},
                                       {"confusion_on_map", confusion_json(e.covered_metrics())}};
    };
    record(pass.primary, runner.evaluation());
    if (surfel_stage) record(FusionMode::surfel, surfel_eval);
    if (pass.with_frame) record(FusionMode::frame, frame_eval);
    Json stages = Json::object();
    for (const auto& [name, ms] : stats.stages_ms) stages[name] = ms;
    if (surfel_stage)
      for (const auto& [name, ms] : surfel_stage->stage_statistics().medians_ms()) stages["surfel: " + name] = ms;
    passes.push_back({{"primary", semantic::mode_name(pass.primary)},
                      {"fps", stats.fps},
                      {"tracking_failures", stats.tracking_failures},
                      {"surfels", stats.surfels},
                      {"labels", stats.labels},
                      {"merges", runner.pipeline()->semantic().counts().merges},
                      {"merges_vetoed", runner.pipeline()->semantic().counts().merges_vetoed},
                      {"prob_bytes_segment", stats.prob_bytes_segment},
                      {"prob_bytes_surfel", stats.prob_bytes_surfel},
                      {"memory", memory},
                      {"ate_rmse_m", stats.trajectory ? Json(stats.trajectory->ate_rmse_m) : Json(nullptr)},
                      {"stages_ms", stages}});
    std::fprintf(stderr, "  room %llu, pass %s: %zu frames, %.2f frames/s, %u surfels, %u labels, %u tracking failures\n",
                 static_cast<unsigned long long>(seed), semantic::mode_name(pass.primary), stats.frames, stats.fps,
                 stats.surfels, stats.labels, stats.tracking_failures);
  }
  room["modes"] = modes;
  room["passes"] = passes;
  return room;
}

struct Spread {
  double mean = NAN, sd = NAN, min = NAN, max = NAN;
};

Spread spread(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(v.size());
  double sq = 0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.sd = v.size() > 1 ? std::sqrt(sq / double(v.size() - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

std::string pct(double v) {
  if (std::isnan(v)) return "–";
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * v);
  return b;
}

std::string pm(const Spread& s) { return pct(s.mean) + " ± " + pct(s.sd); }

// Per mode: per-room summaries (all pixels, and the map's own pixels).
struct ModeRooms {
  std::vector<semantic::SemanticSummary> all, on_map;
};

// A pass's storage row after `frame` frames ([frame, surfels, labels, segment-wise bytes, per-surfel
// bytes]; null for a pass without one).
const Json* memory_row(const Json& pass, std::size_t frame) {
  if (!pass.contains("memory")) return nullptr;
  for (const Json& row : pass["memory"])
    if (row[0].get<std::size_t>() == frame) return &row;
  return nullptr;
}

// Class-probability storage of the segment-wise passes, room by room: labels × (N + 1) floats against
// the surfels × N floats per-surfel fusion would hold, at the last evaluated frame and, where the
// pass ran on (--memory-frames), at its end.
std::string storage_table(const Options& o, const std::vector<Json>& rooms, Json& summary) {
  std::ostringstream t;
  const bool ran_on = o.memory_frames > o.frames;
  const auto ratio = [](const Json& row) {
    const double surfel = row[4].get<double>();
    return surfel > 0 ? row[3].get<double>() / surfel : NAN;
  };
  const auto percent3 = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f %%", 100.0 * v);
    return std::string(b);
  };
  const auto cell = [&](const Json* row, bool bytes, std::vector<double>& ratios) {
    if (!row) return std::string("–");
    ratios.push_back(ratio(*row));
    std::string c = std::to_string((*row)[2].get<std::size_t>()) + " / " + std::to_string((*row)[1].get<std::size_t>());
    if (bytes) c += " / " + std::to_string((*row)[3].get<std::size_t>()) + " B";
    return c + " / " + percent3(ratios.back());
  };
  const auto mean_cell = [&](const std::vector<double>& v) {
    if (v.empty()) return std::string("–");
    const Spread sp = spread(v);
    return percent3(sp.mean) + " (max " + percent3(sp.max) + ")";
  };
  for (const std::string mode : {"segment", "geometric"}) {
    std::vector<double> at_eval, at_end;
    std::ostringstream rows;
    for (const Json& room : rooms)
      for (const Json& p : room["passes"]) {
        if (p["primary"] != mode) continue;
        rows << "| " << room["seed"].get<std::uint64_t>() << " | " << cell(memory_row(p, o.frames), false, at_eval)
             << " | " << (ran_on ? cell(memory_row(p, o.memory_frames), true, at_end) : std::string("–")) << " |\n";
      }
    if (at_eval.empty() && at_end.empty()) continue;
    t << "\nClass-probability storage, " << mode << " pass (labels × (N+1) floats against surfels × N floats):\n\n"
      << "| room | frame " << o.frames << ": labels / surfels / ratio | frame "
      << (ran_on ? std::to_string(o.memory_frames) : std::string("–")) << ": labels / surfels / bytes / ratio |\n"
      << "|---|---|---|\n"
      << rows.str() << "| mean | " << mean_cell(at_eval) << " | " << mean_cell(at_end) << " |\n";
    const auto mean_or_null = [](const std::vector<double>& v) { return v.empty() ? Json(nullptr) : Json(spread(v).mean); };
    summary["storage"][mode] = {{"eval_frame", o.frames},
                                {"ratio_at_eval_mean", mean_or_null(at_eval)},
                                {"end_frame", ran_on ? o.memory_frames : 0},
                                {"ratio_at_end_mean", mean_or_null(at_end)},
                                {"ratio_at_end_max", at_end.empty() ? Json(nullptr) : Json(spread(at_end).max)}};
  }
  return t.str();
}

// One row per frame of each segment-wise pass: frames processed so far, surfels, labels in use,
// and the two storages in bytes.
void write_memory_csv(const std::filesystem::path& file, const std::vector<Json>& rooms) {
  std::ofstream out(file);
  out << "mode,seed,frame,surfels,labels,prob_bytes_segment,prob_bytes_surfel\n";
  for (const Json& room : rooms)
    for (const Json& p : room["passes"])
      for (const Json& row : p.value("memory", Json::array())) {
        out << p["primary"].get<std::string>() << "," << room["seed"].get<std::uint64_t>();
        for (const Json& v : row) out << "," << v.get<std::uint64_t>();
        out << "\n";
      }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string report(const Options& o, const std::vector<Json>& rooms, Json& summary) {
  std::ostringstream t;
  std::map<std::string, ModeRooms> by_mode;
  for (const Json& room : rooms)
    for (const auto& [name, m] : room["modes"].items()) {
      const auto frames = m["frames"].get<std::uint64_t>();
      const auto on_map = metrics_from(m["confusion_on_map"], frames).summary();
      by_mode[name].all.push_back(
          pipeline::SemanticEvaluation::with_coverage(metrics_from(m["confusion"], frames).summary(), on_map));
      by_mode[name].on_map.push_back(on_map);
    }
  std::string seeds;
  for (const Json& room : rooms) seeds += (seeds.empty() ? "" : ", ") + std::to_string(room["seed"].get<std::uint64_t>());
  t << rooms.size() << " rooms (seeds " << seeds << "), " << o.frames << " frames each, every " << o.eval_every
    << "th frame evaluated, " << (o.gt_poses ? "fused at ground-truth poses" : "tracked") << ".\n\n";
  t << "Per-class accuracy (%), mean over the rooms that show the class; all labelled pixels (where the map has "
       "no surface, the frame's network class):\n\n| mode |";
  for (int c = 1; c < class_count; ++c) t << " " << class_names[c] << " |";
  t << " class avg | pixel avg | mIoU |\n|---|";
  for (int c = 1; c < class_count + 3; ++c) t << "---|";
  t << "\n";
  const auto mean_of = [](const std::vector<semantic::SemanticSummary>& v, auto get) {
    std::vector<double> x;
    for (const auto& s : v)
      if (const double g = get(s); !std::isnan(g)) x.push_back(g);
    return spread(x);
  };
  for (const auto m : o.modes) {
    const auto it = by_mode.find(semantic::mode_name(m));
    if (it == by_mode.end()) continue;
    const auto& v = it->second.all;
    t << "| " << it->first << " |";
    Json per_class = Json::object();
    for (int c = 1; c < class_count; ++c) {
      const Spread s = mean_of(v, [c](const semantic::SemanticSummary& x) { return x.per_class_acc[c]; });
      t << " " << pct(s.mean) << " |";
      per_class[std::string(class_names[c])] = std::isnan(s.mean) ? Json(nullptr) : Json(s.mean);
    }
    const auto px = mean_of(v, [](const auto& x) { return x.pixel_acc; });
    const auto ca = mean_of(v, [](const auto& x) { return x.class_acc; });
    const auto mi = mean_of(v, [](const auto& x) { return x.miou; });
    t << " " << pct(ca.mean) << " | " << pct(px.mean) << " | " << pct(mi.mean) << " |\n";
    const auto& w = it->second.on_map;
    const auto cov = mean_of(v, [](const auto& x) { return x.coverage; });
    const auto wpx = mean_of(w, [](const auto& x) { return x.pixel_acc; });
    const auto wca = mean_of(w, [](const auto& x) { return x.class_acc; });
    const auto spread_json = [](const Spread& s) { return Json{{"mean", s.mean}, {"sd", s.sd}, {"min", s.min}, {"max", s.max}}; };
    summary[it->first] = {{"rooms", v.size()},
                          {"pixel_acc", spread_json(px)},
                          {"class_acc", spread_json(ca)},
                          {"miou", spread_json(mi)},
                          {"coverage", spread_json(cov)},
                          {"on_map_pixel_acc", spread_json(wpx)},
                          {"on_map_class_acc", spread_json(wca)},
                          {"per_class", per_class}};
  }
  t << "\nMean ± standard deviation over rooms [min – max]; \"on map\": only the pixels the map labelled:\n\n"
       "| mode | pixel avg | class avg | mIoU | coverage | on map: pixel avg | on map: class avg |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const auto m : o.modes) {
    const auto it = summary.find(semantic::mode_name(m));
    if (it == summary.end()) continue;
    const auto cell = [&](const char* key) {
      const Json& s = (*it)[key];
      return pct(s["mean"].get<double>()) + " ± " + pct(s["sd"].get<double>()) + " [" + pct(s["min"].get<double>()) +
             " – " + pct(s["max"].get<double>()) + "]";
    };
    t << "| " << it.key() << " | " << cell("pixel_acc") << " | " << cell("class_acc") << " | " << cell("miou") << " | "
      << cell("coverage") << " | " << cell("on_map_pixel_acc") << " | " << cell("on_map_class_acc") << " |\n";
  }
  // Paired differences, room by room, against the network alone and against per-surfel fusion
  // (the spread of a difference is what says whether it holds across rooms).
  for (const std::string reference : {"frame", "surfel"}) {
    if (!by_mode.count(reference)) continue;
    t << "\nRoom by room against the " << reference << " mode (points; mean ± sd, rooms where the mode is ahead):\n\n"
      << "| mode | pixel avg − " << reference << " | class avg − " << reference << " |\n|---|---|---|\n";
    const auto& f = by_mode[reference].all;
    for (const auto m : o.modes) {
      const std::string name = semantic::mode_name(m);
      if (name == reference || name == "frame" || !by_mode.count(name)) continue;
      const auto& v = by_mode[name].all;
      std::vector<double> dp, dc;
      for (std::size_t r = 0; r < std::min(v.size(), f.size()); ++r)
        dp.push_back(v[r].pixel_acc - f[r].pixel_acc), dc.push_back(v[r].class_acc - f[r].class_acc);
      const auto ahead = [](const std::vector<double>& d) {
        return std::to_string(std::count_if(d.begin(), d.end(), [](double x) { return x > 0; })) + "/" +
               std::to_string(d.size());
      };
      t << "| " << name << " | " << pm(spread(dp)) << " (" << ahead(dp) << ") | " << pm(spread(dc)) << " ("
        << ahead(dc) << ") |\n";
    }
  }
  t << "\nPer pass, mean over rooms: frames/s, stage medians (ms), memory at the end of the room:\n\n";
  std::map<std::string, std::vector<const Json*>> by_pass;
  for (const Json& room : rooms)
    for (const Json& p : room["passes"]) by_pass[p["primary"].get<std::string>()].push_back(&p);
  for (const auto& [name, ps] : by_pass) {
    std::vector<double> fps;
    std::map<std::string, std::vector<double>> stages;
    std::size_t seg = 0, surf = 0;
    for (const Json* p : ps) {
      fps.push_back((*p)["fps"].get<double>());
      for (const auto& [stage, ms] : (*p)["stages_ms"].items()) stages[stage].push_back(ms.get<double>());
      seg = std::max(seg, (*p)["prob_bytes_segment"].get<std::size_t>());
      surf = std::max(surf, (*p)["prob_bytes_surfel"].get<std::size_t>());
    }
    char b[64];
    std::snprintf(b, sizeof b, "%.2f", spread(fps).mean);
    t << "- " << name << " pass: " << b << " frames/s;";
    for (const auto& [stage, v] : stages) {
      std::snprintf(b, sizeof b, "%.1f", spread(v).mean);
      t << " " << stage << " " << b << ";";
    }
    t << " class probabilities (largest room): " << seg << " B segment-wise vs " << surf << " B per-surfel\n";
  }
  t << storage_table(o, rooms, summary);
  return t.str();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::filesystem::create_directories(o.out / "rooms");
    gpu::Context ctx{cli::default_context_config()};
    std::vector<Json> rooms;
    for (const auto seed : o.seeds) {
      const auto file = o.out / "rooms" / (std::to_string(seed) + ".json");
      if (!o.fresh && std::filesystem::exists(file)) {
        Json room = Json::parse(std::ifstream(file));
        if (room["frames"] == o.frames && room["eval_every"] == o.eval_every && room["gt_poses"] == o.gt_poses &&
            room.value("memory_frames", o.frames) == o.memory_frames &&
            room.value("semantic_edge_confidence", -1.0f) == o.edge_confidence &&
            room.value("merge_veto_gamma", -1.0f) == o.merge_veto_gamma) {
          std::fprintf(stderr, "  room %llu: reusing %s\n", static_cast<unsigned long long>(seed), file.c_str());
          rooms.push_back(std::move(room));
          continue;
        }
      }
      rooms.push_back(run_room(seed, o, ctx));
      const auto tmp = file.string() + ".tmp";
      std::ofstream(tmp) << rooms.back().dump(1) << "\n";
      std::filesystem::rename(tmp, file);
    }
    Json summary = Json::object();
    const std::string table = report(o, rooms, summary);
    std::cout << table;
    std::ofstream(o.out / "table.md") << table;
    std::ofstream(o.out / "summary.json") << summary.dump(1) << "\n";
    write_memory_csv(o.out / "memory.csv", rooms);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "semantic_modes: " << e.what() << "\n";
    return 1;
  }
}
