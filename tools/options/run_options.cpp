#include "options/run_options.hpp"

#include <filesystem>
#include <limits>

namespace semap::cli {
namespace {

constexpr long kMany = std::numeric_limits<int>::max();

}  // namespace

bool is_synth(const std::string& s) { return s == "synth" || s.rfind("synth:", 0) == 0; }

std::optional<bool> read_depth_registered(Args& args) {
  const std::string v = args.text("depth-registered", "auto",
                                  "whether the input's depth is registered to its colour (yes: colour joins "
                                  "tracking, no: geometry only; auto: as the input says)");
  if (v == "auto") return std::nullopt;
  if (v == "yes") return true;
  if (v == "no") return false;
  throw UsageError(args.command() + ": " + args.where("depth-registered") + ": expected auto, yes or no, got '" + v + "'");
}

std::unique_ptr<io::FrameSource> open_input(const SessionOptions& o, io::SourceOptions so) {
  so.start = std::size_t(o.start);
  so.max_frames = std::size_t(o.frames);
  if (o.depth_registered) so.depth_registered = o.depth_registered;
  if (o.openni) {
    const std::string& v = *o.openni;
    const bool file = std::filesystem::path(v).extension() == ".oni";
    return io::open_source(v.empty() ? "openni" : file ? v : "openni:" + v, so);
  }
  if (!o.sequence) {
    if (so.max_frames == 0) so.max_frames = std::size_t(kDefaultFrames);
    return io::open_source("synth:" + std::to_string(o.seed), so);
  }
  std::string sequence = *o.sequence;
  if (sequence == "synth") sequence = "synth:" + std::to_string(o.seed);  // --seed picks the room
  if (is_synth(sequence) && so.max_frames == 0) so.max_frames = std::size_t(kDefaultFrames);
  return io::open_source(sequence, so);
}

std::string SessionOptions::input_name() const {
  if (openni) return "openni";
  if (!sequence) return "run-default";
  if (is_synth(*sequence)) return "synth-" + (sequence->size() > 6 ? sequence->substr(6) : std::to_string(seed));
  std::filesystem::path p(*sequence);
  while (!p.empty() && p.filename().empty()) p = p.parent_path();  // "dir/" -> "dir"
  const std::string name = p.stem().string();
  return name.empty() || name == "." || name == ".." ? "run" : name;
}

pipeline::RunnerConfig read_runner_options(Args& args, const SessionDefaults& defaults) {
  pipeline::RunnerConfig r;
  const std::string mode = args.text("mode", "segment",
                                     "semantic mode: segment (the method), geometric (geometric edges only), surfel "
                                     "(per-surfel Bayesian fusion), frame (the CNN alone)");
  const auto model = args.optional_text("model", "ONNX model (default: the shipped Low-Res Net built into semap)");
  const long capacity = args.integer("capacity", 2'000'000, "surfel capacity of the map", 1000, 2'000'000);
  const long labels = args.integer("label-capacity", 16384, "capacity of the segment label table", 16, 1'000'000);
  const double edge_confidence =
      args.real("semantic-edge-confidence", double(segment::SemanticEdgeConfig{}.min_confidence),
                "two cells the network is less sure of than this draw no semantic edge (0: paper eq. 4)", 0.0, 1.0);
  const double veto_gamma =
      args.real("merge-veto-gamma", double(semantic::FusionConfig{}.merge_veto_gamma),
                "refuse to merge two labels each settled with this confidence on different classes (0: never)", 0.0, 1e6);
  const long warmup = args.integer("warmup", defaults.warmup, "frames left out of the timings", 0, kMany);
  const long eval_every = args.integer("eval-every", long(defaults.eval_every),
                                       "evaluate the map against the labels every N-th labelled frame (0: never)", 0, kMany);
  const long max_bad = args.integer("max-bad-frames", 10, "stop after this many unreadable or unusable frames in a row", 1, kMany);
  const long max_lost = args.integer("max-lost", 0, "stop after tracking failed this many frames in a row (0: never)", 0, kMany);
  const double degenerate_info =
      args.real("degenerate-info", slam::TrackerConfig{}.degenerate_info,
                "tracking keeps the predicted motion along directions whose information per pixel is below this, "
                "where neither depth nor colour constrains them (0: off)", 0.0, 1e6);
  r.gt_poses = args.flag("gt-poses", "fuse at the ground-truth poses instead of the tracked ones (where known)");
  r.stop_when_full = args.flag("stop-when-full", "stop once the surfel map or the label table is full");
  try {
    r.pipeline.semantic.fusion.mode = semantic::parse_mode(mode);
  } catch (const std::invalid_argument& e) {
    throw UsageError(args.command() + ": " + args.where("mode") + ": " + e.what());
  }
  r.pipeline.slam.map.capacity = std::uint32_t(capacity);
  r.pipeline.semantic.fusion.label_capacity = std::uint32_t(labels);
  r.pipeline.semantic.semantic_edge_confidence = float(edge_confidence);
  r.pipeline.semantic.fusion.merge_veto_gamma = float(veto_gamma);
  r.pipeline.slam.warmup_frames = std::size_t(warmup);
  r.pipeline.slam.tracker.degenerate_info = r.pipeline.slam.recovery.degenerate_info = degenerate_info;
  if (model) r.pipeline.model = *model;
  r.eval_every = std::size_t(eval_every);
  r.max_bad_frames = std::size_t(max_bad);
  r.max_lost_frames = std::size_t(max_lost);
  return r;
}

SessionOptions read_session_options(Args& args, const SessionDefaults& defaults) {
  SessionOptions o;
  o.frames = args.integer("frames", 0, "process at most N frames (0: all; the default room has 300)", 0, kMany);
  o.start = args.integer("start", 0, "skip the first K frames of the input", 0, kMany);
  o.seed = args.integer("seed", kDefaultSeed, "room of the default input and of 'synth'", 0, kMany);
  o.device = args.text("device", "", "Vulkan device by index or name substring (else SEMAP_DEVICE, else the best)");
  o.depth_registered = read_depth_registered(args);
  o.runner = read_runner_options(args, defaults);
  o.progress_every = std::size_t(args.integer("progress-every", long(defaults.progress_every),
                                              "progress line every N frames when stderr is not a terminal (0: none)", 0, kMany));
  o.quiet = args.flag("quiet", "no progress line");
  o.validation = args.flag("validation", "run with the Vulkan validation layer (messages are warnings; exit status 1)");
  return o;
}

void read_input(Args& args, SessionOptions& o) {
  o.openni = args.optional_value("openni", "read an OpenNI2 device (first one, or --openni URI) or a recording (--openni FILE.oni)");
  o.sequence = args.positional("SEQUENCE",
                               "TUM / ICL-NUIM folder, NYU or SUN RGB-D frames, an image, synth[:SEED] (default: the "
                               "embedded synthetic room, seed " + std::to_string(kDefaultSeed) + ", " +
                                   std::to_string(kDefaultFrames) + " frames)");
}

void check_runner_options(const std::string& command, const pipeline::RunnerConfig& r) {
  if (r.pipeline.model.extension() != ".onnx" && !r.pipeline.model.empty())
    throw UsageError(command + ": --model expects an .onnx file, got '" + r.pipeline.model.string() + "'");
}

void check_session_options(const std::string& command, const SessionOptions& o) {
  if (o.sequence && o.openni) throw UsageError(command + ": give either SEQUENCE or --openni, not both");
  check_runner_options(command, o.runner);
}

}  // namespace semap::cli
