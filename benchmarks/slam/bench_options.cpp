#include "bench_options.hpp"

#include "options/args.hpp"
#include "options/run_options.hpp"

#include <limits>

namespace semap::bench {
namespace {

constexpr long kMany = std::numeric_limits<int>::max();

}  // namespace

SplitArguments split_arguments(int argc, char** argv) {
  SplitArguments out;
  out.benchmark.push_back(argv[0]);
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]).rfind("--benchmark_", 0) == 0) out.benchmark.push_back(argv[i]);
    else out.ours.emplace_back(argv[i]);
  }
  return out;
}

SequenceOptions read_sequence_options(cli::Args& args) {
  if (const auto config = args.optional_text("config", "read options from this file (JSON or key = value lines)"))
    args.load_config(*config);
  SequenceOptions o;
  o.start = std::size_t(args.integer("start", 0, "TUM-layout sequences: skip this many frames", 0, kMany));
  o.intrinsics_preset = args.text("intrinsics", "", "TUM-layout sequences: this intrinsics preset (kinect, freiburg1, ...) instead of camera.txt or the folder's name");
  o.gt_offset_s = 1e-3 * args.real("gt-offset-ms", 0.0, "TUM-layout sequences: take the ground truth this many ms after the frame's time", -1000.0, 1000.0);
  o.colour_time = args.flag("colour-time", "TUM-layout sequences: stamp frames with the colour's time instead of the depth's");
  o.full_res = args.flag("full-res", "track and fuse TUM-layout sequences at the recorded size instead of 320x240");
  // Calibration probes: a wrong focal length or depth unit shows up as a scale error that the
  // ground-truth poses alone cannot fuse away.
  o.focal_scale = args.real("focal-scale", o.focal_scale, "multiply a TUM-layout sequence's focal lengths", 0.01, 100.0);
  o.depth_scale = args.real("depth-scale", o.depth_scale, "multiply a TUM-layout sequence's depths", 0.01, 100.0);
  o.depth_registered = cli::read_depth_registered(args);
  return o;
}

slam::SlamConfig read_slam_config(cli::Args& args) {
  slam::SlamConfig c;
  c.map.cleanup_interval = std::uint32_t(args.integer("cleanup-interval", long(c.map.cleanup_interval),
                                                      "frames between surfel-map cleanups", 1, kMany));
  c.track_min_conf = float(args.real("track-min-conf", c.track_min_conf,
                                     "confidence a surfel needs to be drawn into the tracking model", 0.0, 1e6));
  c.render_at_prediction = args.flag("render-at-prediction",
                                     "draw the next frame's tracking model at the pose the constant-velocity model predicts");
  c.constant_velocity = !args.flag("no-constant-velocity", "start tracking at the last pose, not at the extrapolated one");
  c.preprocess.range.max_m = float(args.real("max-depth-m", c.preprocess.range.max_m, "depth beyond this is invalid, metres", 0.2, 100.0));
  c.preprocess.bilateral = !args.flag("no-bilateral", "leave the bilateral depth filter out");
  c.render_footprint_px = float(args.real("render-footprint-px", c.render_footprint_px,
                                          "splat disc radius cap of the tracking model in pixels (0: one pixel each)", 0.0, 64.0));
  c.model_blend_rel = float(args.real("model-blend-rel", c.model_blend_rel,
                                      "blend the tracking model's surfels within this fraction of the depth (0: closest only)",
                                      0.0, 1.0));
  c.tracker.rgb_weight = float(args.real("rgb-weight", c.tracker.rgb_weight, "weight of the photometric term", 0.0, 1e6));
  c.tracker.photometric_levels = int(args.integer("photometric-levels", c.tracker.photometric_levels,
                                                  "the photometric term on the finest this many pyramid levels", 0, 3));
  c.tracker.conf_full = float(args.real("track-conf-full", c.tracker.conf_full,
                                        "weight tracking correspondences by min(1, model confidence / this) (0: off)",
                                        0.0, 1e6));
  c.recovery.conf_full = c.tracker.conf_full;
  c.tracker.huber_m = float(args.real("huber-m", c.tracker.huber_m, "Huber threshold of the ICP residuals (with --icp-t-nu 0; else the first frame's scale), metres", 0.0, 10.0));
  c.tracker.max_dist_m = float(args.real("max-dist-m", c.tracker.max_dist_m,
                                         "largest point distance of an ICP association at the finest level, metres", 0.0, 10.0));
  c.tracker.max_dist_growth = float(args.real("max-dist-growth", c.tracker.max_dist_growth,
                                              "factor of that distance per coarser pyramid level", 0.1, 100.0));
  c.tracker.max_dist_ref_depth_m = float(args.real("max-dist-ref-depth-m", c.tracker.max_dist_ref_depth_m,
                                                   "beyond this depth the association distance grows with depth squared (0: off)",
                                                   0.0, 100.0));
  c.tracker.icp_t_nu = float(args.real("icp-t-nu", c.tracker.icp_t_nu,
                                       "Student-t weights (this nu) on the ICP residuals, their scale estimated each iteration (0: Huber)",
                                       0.0, 1e3));
  c.tracker.photometric_t_nu = float(args.real("photometric-t-nu", c.tracker.photometric_t_nu,
                                               "the same for the photometric residuals (0: Huber)", 0.0, 1e3));
  c.tracker.gate_sigmas = float(args.real("gate-sigmas", c.tracker.gate_sigmas,
                                          "with --icp-t-nu: association distance this many ICP scales (0: fixed distance)",
                                          0.0, 1e3));
  c.tracker.min_gate_m = float(args.real("min-gate-m", c.tracker.min_gate_m,
                                         "least association distance with --gate-sigmas, metres", 0.0, 10.0));
  c.tracker.icp_scale_min_m = float(args.real("icp-scale-min-m", c.tracker.icp_scale_min_m,
                                              "lower bound of the estimated ICP scale, metres", 1e-5, 10.0));
  c.tracker.degenerate_ratio = args.real("degenerate-ratio", c.tracker.degenerate_ratio,
                                        "keep the prediction along eigen-directions of the tracking system whose eigenvalue is below this times the largest (0: off)",
                                        0.0, 1.0);
  c.tracker.degenerate_info = args.real("degenerate-info", c.tracker.degenerate_info,
                                       "the same where the eigenvalue per associated pixel is below this (0: off)", 0.0, 1e6);
  c.recovery.degenerate_info = c.tracker.degenerate_info;
  c.tracker.degenerate_prediction_m = args.real("degenerate-prediction-m", c.tracker.degenerate_prediction_m,
                                               "with --degenerate-info/-ratio: hold a weak direction only where the constant-velocity prediction's measured error along it is below this (0: always)",
                                               0.0, 1e3);
  c.recovery.degenerate_prediction_m = c.tracker.degenerate_prediction_m;
  c.degenerate_without_photometric = args.flag("degenerate-without-photometric",
                                               "the degeneracy-aware solve also where tracking has no photometric term");
  c.tracker.prediction_window = int(args.integer("prediction-window", c.tracker.prediction_window,
                                                 "frames of the prediction error's running average", 1, 100000));
  c.recovery.prediction_window = c.tracker.prediction_window;
  c.tracker.motion_prior = args.real("motion-prior", c.tracker.motion_prior,
                                     "damp the tracking step toward the prediction with this times the system's largest eigenvalue (0: off)",
                                     0.0, 1e3);
  c.recovery.degenerate_ratio = c.tracker.degenerate_ratio;
  c.recovery.motion_prior = c.tracker.motion_prior;
  c.recovery.icp_t_nu = c.tracker.icp_t_nu;
  c.recovery.icp_scale_min_m = c.tracker.icp_scale_min_m;
  c.map.min_normal_cos = float(args.real("fuse-normal-cos", c.map.min_normal_cos,
                                         "least normal agreement (cosine) for a pixel to merge into a surfel", -1.0, 1.0));
  c.map.depth_diff_rel = float(args.real("fuse-depth-rel", c.map.depth_diff_rel,
                                         "largest relative depth difference for a pixel to merge into a surfel", 0.0, 10.0));
  c.map.coarsen_ratio = float(args.real("coarsen-ratio", c.map.coarsen_ratio,
                                        "radius ratio above which a merge only raises the confidence", 0.0, 100.0));
  c.map.max_unseen = std::uint32_t(args.integer("max-unseen", long(c.map.max_unseen),
                                                "frames an unstable surfel may go unseen before it is removed", 0, kMany));
  for (int l = 0; l < 3; ++l) {
    c.tracker.iterations[l] = int(args.integer("iterations" + std::to_string(l), c.tracker.iterations[l],
                                               "Gauss-Newton iterations at pyramid level " + std::to_string(l), 0, 1000));
    c.tracker.rotation_iterations[l] =
        int(args.integer("rotation-iterations" + std::to_string(l), c.tracker.rotation_iterations[l],
                         "rotation-only Gauss-Newton iterations before them at level " + std::to_string(l), 0, 1000));
  }
  c.tracker.convergence = args.real("convergence", c.tracker.convergence,
                                    "end a level's iterations when the step |xi| falls below this", 0.0, 1.0);
  c.tracker.min_normal_cos = float(args.real("normal-cos", c.tracker.min_normal_cos,
                                             "least normal agreement (cosine) of an ICP association", -1.0, 1.0));
  c.tracker.rolling_shutter_readout_s =
      1e-3f * float(args.real("rolling-shutter-ms", 1e3 * c.tracker.rolling_shutter_readout_s,
                              "correct each frame row for the sensor's rolling-shutter readout of this many ms (0: global shutter; negative: bottom row first)",
                              -1000.0, 1000.0));
  c.tracker.rolling_shutter_velocity_from_guess =
      args.flag("rolling-shutter-guess-velocity", "with --rolling-shutter-ms: the velocity of the constant-velocity guess, not re-estimated per iteration");
  c.deskew_fused_frame = args.flag("rolling-shutter-deskew", "with --rolling-shutter-ms: fuse the frame's points moved to its pose's time");
  c.tracker.rolling_shutter_reference = float(args.real("rolling-shutter-reference", c.tracker.rolling_shutter_reference,
                                                        "where in the readout the frame's time lies (0 first row, 0.5 middle, 1 last)",
                                                        0.0, 1.0));
  c.time_scaled_velocity = !args.flag("no-time-scaled-velocity", "extrapolate the last motion as it was, not to the frame interval");
  c.recover = !args.flag("no-recover", "count a failed frame as failed without a second attempt");
  return c;
}

SlamBenchOptions read_slam_bench_options(cli::Args& args) {
  SlamBenchOptions o;
  o.sequence = read_sequence_options(args);
  o.sequence.noise = !args.flag("no-noise", "the synthetic handheld sequence without its depth noise and dropouts");
  o.sequence.synthetic_speed = args.real("synthetic-speed", o.sequence.synthetic_speed,
                                         "the synthetic handheld sequence's motion this many times faster", 0.01, 100.0);
  o.sequence.synthetic_readout_s =
      1e-3 * args.real("synthetic-rolling-shutter-ms", 1e3 * o.sequence.synthetic_readout_s,
                       "render the synthetic handheld sequence with a rolling shutter of this readout (each row at its own pose; the frame's time at the middle row)",
                       0.0, 1000.0);
  o.slam = read_slam_config(args);
  o.frames = std::size_t(args.integer("frames", 0, "frames of each sequence (0: 300 synthetic, 600 of 7scenes-a)", 0, kMany));
  if (const auto json = args.optional_text("json", "write the figures to this file instead of stdout")) o.json = *json;
  const std::string open3d = args.text("open3d", "on", "Open3D's RGB-D odometry beside ours (on), left out (off) or alone (only)");
  if (open3d == "on") o.open3d = Open3dMode::on;
  else if (open3d == "off") o.open3d = Open3dMode::off;
  else if (open3d == "only") o.open3d = Open3dMode::only;
  else throw cli::UsageError(args.command() + ": --open3d expects on, off or only, got '" + open3d + "'");
  if (const auto dir = args.optional_text("trajectories", "write each sequence's estimate and ground truth (TUM format) into this folder"))
    o.trajectories = *dir;
  o.agreement = !args.flag("no-agreement", "leave the depth agreement of the trajectories out");
  o.gt_map_frames = std::size_t(args.integer("gt-map-frames", 0, "fuse the first N frames at their ground-truth poses", 0, kMany));
  o.gt_motion_guess = args.flag("gt-motion-guess", "a probe: start each frame's tracking from the ground truth's motion since the last frame");
  o.model_check = args.flag("model-check", "per frame: the model's depth against the input depth, on stderr");
  o.room_seed = std::uint64_t(args.integer("room-seed", long(o.room_seed), "seed of the synthetic room slam/synth-room runs (e.g. a reserved room, 7001-7010)", 0, kMany));
  o.verbose = args.flag("verbose", "per frame: the tracking result and pose errors, on stderr");
  return o;
}

}  // namespace semap::bench
