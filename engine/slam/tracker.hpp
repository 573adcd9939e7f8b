// Frame-to-model tracking (DESIGN.md "Tracking"; modelled on InfiniTAM v3's extended tracker):
// coarse-to-fine Gauss-Newton over the frame's pyramid against model maps rendered at a
// reference pose, point-to-plane ICP plus a weighted photometric term, Huber weights, the
// normal equations reduced on the GPU (slam/icp_reduce) and the 6×6 system solved with Eigen's
// LDLT on the host: one submission per iteration, made by the caller. Failure is detected and
// reported.
#pragma once

#include "gpu/command_stream.hpp"
#include "slam/icp_reduce.hpp"
#include "slam/preprocess.hpp"
#include "slam/surfel_map.hpp"

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace semap::slam {

struct TrackerConfig {
  std::array<int, 3> iterations{10, 6, 4};  // per level, finest (0) first; levels beyond the pyramid are ignored
  // Per level, Gauss-Newton iterations that solve for the rotation alone (the 3×3 ω block of the
  // system, t held) before the level's full 6-DoF iterations: under fast rotation the coarse
  // level's first steps otherwise trade rotation for translation (InfiniTAM's 'r' levels).
  std::array<int, 3> rotation_iterations{0, 0, 0};
  float max_dist_m = 0.1f;                  // association distance at the finest level ...
  float max_dist_growth = 2.0f;             // ... times this per coarser level ...
  float max_dist_ref_depth_m = 0.0f;        // ... and (z / this)² beyond this depth (0: at any depth)
  float min_normal_cos = 0.8f;              // association: normals within ~37°
  // Huber threshold of point-to-plane residuals (with icp_t_nu = 0). 1 cm rather than 2: on 80 frames of TUM fr1/rpy
  // 2.71 against 3.38 cm ATE, the synthetic handheld sequence 0.17 against 0.19 cm, 7scenes-a
  // 0.56 against 0.59 cm (benchmarks/RESULTS.md, issue 14).
  float huber_m = 0.01f;
  // λ of the photometric term relative to ICP (0: geometry only). On TUM fr1/rpy (80 frames) 0, 0.05
  // and 0.2 gave 9.6, 5.0 and 3.4 cm ATE: the intensity term resolves the rotation/translation
  // ambiguity that point-to-plane ICP leaves under fast rotation (benchmarks/RESULTS.md).
  float rgb_weight = 0.2f;
  // The photometric term on the finest this many levels. At a coarse level the frame's intensity
  // is block-averaged while the model's is full-resolution, which biases that level alone (a
  // noise-free frame tracked against itself at level 2 moves 3.8 mm, 0.13°; the finest level
  // after it takes that back): measured with all levels on, level 0 only is not yet measured.
  int photometric_levels = 3;
  float photometric_huber = 0.1f;
  // > 0: each correspondence (ICP and photometric) weighted by min(1, conf / this), conf the
  // model surfel's confidence (≈ its observations); 0: every drawn surfel alike. With a tracking
  // model that draws every surfel (SlamConfig::track_min_conf 0), surfaces seen once take part
  // without pulling the solve as much as confirmed ones (benchmarks/RESULTS.md, issue 14).
  float conf_full = 0.0f;
  // Robust residual scales estimated from the residuals (issue 14, round four; DVO, Kerl et al.
  // 2013). icp_t_nu > 0: the point-to-plane residuals weighted by a Student-t weight with ν =
  // icp_t_nu (common/tracking.glsl student_t_weight) instead of Huber's, with a scale σ per pyramid
  // level that each iteration moves to σ² = (ν+1)/ν · Σ w r² / n of the iteration before (the
  // t distribution's fixed point), clamped to icp_scale_min_m .. icp_scale_max_m; it starts at
  // huber_m on the first frame and at the previous frame's final value after it.
  // photometric_t_nu: the same for the intensity residuals (from photometric_huber, clamped to
  // photometric_scale_min .. max). 0: Huber with the fixed thresholds above.
  // The default, ν = 5 with σ ≥ 1 cm (the Huber threshold's value), weighs residuals within ~1 cm
  // as Huber 1 cm did and lets farther ones pull less the farther they are (Huber: a constant
  // 1 cm), σ following the residuals where they are wider: whole sequences, TUM fr1/rpy 2.47 ->
  // 2.36 cm ATE (steps over 1.5 cm 12-13 -> 7, the worst 42 -> 27 mm), 7scenes-a 5.03 -> 4.95 cm,
  // the synthetic handheld sequence 0.22 -> 0.22 cm; a floor of 2 mm instead costs 7scenes-a
  // 0.4 cm and the synthetic sequence 0.02 cm (benchmarks/RESULTS.md, issue 14, round four).
  float icp_t_nu = 5.0f;
  float photometric_t_nu = 0.0f;
  float icp_scale_min_m = 0.01f, icp_scale_max_m = 0.05f;
  float photometric_scale_min = 0.01f, photometric_scale_max = 0.5f;
  // > 0 (with icp_t_nu > 0): from a level's second iteration on, the association distance is
  // gate_sigmas · σ of that level, at least min_gate_m and at most the fixed distance above
  // (max_dist_m · growth^level): each frame gets the gate its own residuals ask for. Off: it
  // helps TUM on 80 frames (4σ: 2.82 -> 2.09 cm) and costs the synthetic sequence and 7scenes-a,
  // whose residual scales are smaller than TUM's although they want the wider gate.
  float gate_sigmas = 0.0f;
  float min_gate_m = 0.01f;
  // Degeneracy-aware solve (issue 14, round five; after Zhang & Singh, ICRA 2016, "solution
  // remapping"). Where the scene leaves a motion unconstrained (a bare wall and the ceiling:
  // translation along their intersection), the normal equations' eigenvalue along it is small and
  // the Gauss-Newton step there follows noise and model bias. Eigenvalues of the full 6x6 system
  // (t in metres, ω in radians, so a radian weighs as a metre) below degenerate_ratio × the
  // largest: the step leaves those eigen-directions alone, so the estimate keeps the prediction
  // (constant-velocity guess) along them and still solves the others. 0: off.
  double degenerate_ratio = 0.0;
  // The same test on the information per associated pixel instead: eigenvalue / inliers below
  // this (1/m² along a translation; the eigenvalue ratio above depends on what else the frame
  // constrains, e.g. TUM's texture makes its largest eigenvalue large). 0: off.
  // 0.015 by default (issue 14, round six), on the system of both terms, so a direction is held
  // only where neither the geometry nor the intensity constrains it; where there is no
  // photometric term (rgb_weight 0, e.g. depth not registered to colour) DenseSlam turns the test
  // off (effective_config): geometric weakness alone did not mean a free direction there
  // (7scenes-a 4.95 -> 15.28 cm with it), while the rooms' two-plane and bare-wall views that
  // neither term sees slip without it (300 frames, rooms 7006 / 7007: 9.34 / 7.71 -> 1.70 / 2.88 cm
  // ATE, 7003 38.5 -> 1.04 cm; TUM and the synthetic handheld sequence never trigger it;
  // benchmarks/RESULTS.md, issue 14, sixth round).
  double degenerate_info = 0.015;
  // > 0: a prior on the motion instead, κ |δ + ξ|² with κ = motion_prior × the largest eigenvalue
  // and δ the estimate's deviation from the guess (a damping toward the prediction that only
  // matters where the data's information is of κ's order or below). 0: off.
  double motion_prior = 0.0;
  // > 0 (with degenerate_ratio or degenerate_info): a weak direction keeps the prediction only where
  // the prediction is known to be good along it: the constant-velocity guess's measured error
  // along that direction (the RMS, over recent tracked frames, of the estimate's deviation from its
  // guess: Tracker::observe_prediction_error) below this (metres along a translation, radians
  // along a rotation). Where the motion does not follow the model (a handheld camera's jerks),
  // the weak direction is solved from the data as without the test; with fewer than
  // prediction_min_frames observed, never held. 0: held whatever the prediction's record.
  double degenerate_prediction_m = 0.0;
  int prediction_window = 10;      // frames of the prediction error's running average (1/α)
  int prediction_min_frames = 5;
  // Rolling shutter (issue 14, round seven). A sensor that reads its rows one after another over
  // rolling_shutter_readout_s (Kinect v1's IR camera) sees each row from its own pose: at
  // 100°/s over ~30 ms, rows degrees apart. With a readout > 0 each frame point of row y is moved
  // to the time of the frame's pose with the camera's current velocity (common/tracking.glsl
  // rolling_shutter_point, the row's offset (y + 0.5) / height - rolling_shutter_reference
  // readouts), the velocity re-estimated every iteration from the current estimate and the
  // previous frame's pose (Tracker::set_motion_reference). 0: a global shutter (the kernel
  // without the correction); negative: rows read from the bottom up.
  float rolling_shutter_readout_s = 0.0f;
  // Where in the readout the frame's time (its pose) lies: 0 the first row, 0.5 the middle, 1 the last.
  float rolling_shutter_reference = 0.5f;
  // The correction's velocity from the frame's initial guess (the constant-velocity prediction:
  // the previous frame's motion) instead of re-estimated from the current estimate each iteration.
  bool rolling_shutter_velocity_from_guess = false;
  // Failure tests on the final (finest) iteration.
  float min_inlier_ratio = 0.1f;            // inliers / valid frame pixels
  float max_rms_m = 0.03f;                  // √(Σ w r² / inliers)
  double max_condition = 1e8;               // of the ICP system (eigenvalue ratio)
  float max_translation_m = 0.2f;           // jump from the initial guess
  float max_rotation_deg = 20.0f;
  // A level stops when the Gauss-Newton step |ξ| (metres and radians: 0.1 mm, 0.006°) falls
  // below this. 1e-4 rather than 1e-6 (which few frames reached): 10–14 iterations per frame
  // instead of 17–19 on 80 frames of the three benchmark sequences, their ATE within ±0.12 cm
  // (benchmarks/RESULTS.md, issue 14).
  double convergence = 1e-4;
};

struct TrackResult {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // camera-to-world estimate
  bool ok = false;
  std::string failure;  // why it was rejected, empty when ok
  double inlier_ratio = 0;
  double rms_m = 0;
  double condition = 0;
  int iterations = 0;
  double icp_scale_m = 0;       // the finest level's robust scale at the end (the Huber threshold when fixed)
  double photometric_scale = 0; // the same for the photometric term
  double gate_m = 0;            // the finest level's last association distance
  // The finest level's last system: its eigenvalues' ratio (smallest / largest, 1 / condition of
  // the system the solve used, the motion prior included) and the unit eigenvector of the
  // smallest (t, ω), and how many directions the degeneracy-aware solve left at the prediction
  // there (TrackerConfig::degenerate_ratio; the most over the frame's iterations in weak_max).
  double eigen_ratio = 0;
  double weakest_info = 0;  // the smallest eigenvalue / inliers (TrackerConfig::degenerate_info)
  Eigen::Matrix<double, 6, 1> weakest = Eigen::Matrix<double, 6, 1>::Zero();
  int weak_directions = 0, weak_max = 0;
  // The constant-velocity prediction's measured error along the weakest direction (the RMS of
  // recent deviations, TrackerConfig::degenerate_prediction_m); negative while unknown.
  double weakest_prediction_sd = -1;
};

// Gauss-Newton over the pyramid, one iteration at a time: the tracker records each iteration's
// reduction into a stream it is given and never submits, so the caller owns the submissions
// (one per iteration: the 6×6 solve needs the sums on the host).
// track_frame() below is that loop.
class Tracker {
public:
  Tracker(gpu::Context& ctx, TrackerConfig config = {});

  // A new solve for `frame` against `model`, rendered at model_pose, from `guess`
  // (camera-to-world). frame and model must outlive the solve.
  void start(const Preprocess& frame, const RenderTarget& model, const Eigen::Isometry3d& model_pose,
             const Eigen::Isometry3d& guess);
  // The previous frame's pose (camera-to-world) and the time from it to the frame being solved
  // (seconds): the camera's velocity for the rolling-shutter correction is the motion between it
  // and the current estimate over dt (TrackerConfig::rolling_shutter_readout_s). Kept until
  // changed; without one (or dt <= 0) the correction is off.
  void set_motion_reference(const Eigen::Isometry3d& previous_pose, double dt);
  // Records the next iteration into s; false when the solve has finished (nothing recorded).
  bool record_iteration(gpu::CommandStream& s);
  // After the recorded iteration completed: solves the normal equations and updates the estimate.
  void update();
  // The estimate and its quality (inliers, residual, condition, jump from the guess).
  // valid_pixels: pixels with valid depth at level 0 (the base of the inlier ratio).
  TrackResult result(std::size_t valid_pixels) const;

  const TrackerConfig& config() const { return config_; }

  // A tracked frame's deviation from its prediction, twist_between(guess, estimate) in the model
  // camera: folded into the running second moment of the prediction's error
  // (TrackerConfig::degenerate_prediction_m) with weight 1 / prediction_window.
  void observe_prediction_error(const Eigen::Matrix<double, 6, 1>& deviation);
  // That moment (bias-corrected), or nothing before prediction_min_frames observations.
  const Eigen::Matrix<double, 6, 6>* prediction_covariance() const;

private:
  TrackerConfig config_;
  IcpReduce reduce_;
  gpu::TypedBuffer<float> sums_;
  // The solve in progress.
  const Preprocess* frame_ = nullptr;
  const RenderTarget* model_ = nullptr;
  Eigen::Isometry3d model_pose_ = Eigen::Isometry3d::Identity(), guess_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d rel_ = Eigen::Isometry3d::Identity();  // frame camera -> model camera
  Eigen::Isometry3d rel_guess_ = Eigen::Isometry3d::Identity();  // rel_ at the guess
  // The last full solve's eigen analysis (TrackResult::eigen_ratio, weakest, weak_directions).
  double eigen_ratio_ = 0, weakest_info_ = 0;
  Eigen::Matrix<double, 6, 1> weakest_ = Eigen::Matrix<double, 6, 1>::Zero();
  int weak_ = 0, weak_max_ = 0;
  double weakest_prediction_sd_ = -1;
  // The prediction's error record (observe_prediction_error): running E[δδᵀ], its total weight,
  // the bias-corrected moment and how many frames went in.
  Eigen::Matrix<double, 6, 6> prediction_moment_ = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> prediction_cov_ = Eigen::Matrix<double, 6, 6>::Zero();
  double prediction_weight_ = 0;
  int predictions_observed_ = 0;
  IcpSystem last_;
  // The rolling-shutter motion reference (set_motion_reference).
  Eigen::Isometry3d motion_from_ = Eigen::Isometry3d::Identity();
  double motion_dt_ = 0;
  int level_ = -1, iteration_ = 0, iterations_ = 0;
  bool rotation_phase_ = false;  // the recorded iteration solves for the rotation alone
  bool level_done_ = false;
  // Robust scales per level (TrackerConfig::icp_t_nu, photometric_t_nu), kept from frame to frame,
  // and the association distance of the recorded iteration.
  std::array<float, 3> icp_scale_{}, photometric_scale_{};
  float gate_m_ = 0.0f;
};

// The Gauss-Newton loop with its submissions, the one place where tracking submits: `s` is
// recording (this frame's preprocessing goes with the first iteration), each iteration is one
// submission and a wait (its 6×6 solve needs the sums on the host), and `s` is recording again on
// return, for what follows (fusion). Each completed submission's stage times are appended to
// `times` when given.
TrackResult track_frame(Tracker& tracker, gpu::CommandStream& s, const Preprocess& frame, const RenderTarget& model,
                        const Eigen::Isometry3d& model_pose, const Eigen::Isometry3d& guess, std::size_t valid_pixels,
                        std::vector<gpu::StageTime>* times = nullptr);

// The Gauss-Newton step of the system H ξ = -b (TrackerConfig::degenerate_ratio, motion_prior):
// with degenerate_ratio > 0 the step has no component along the eigen-directions whose eigenvalue
// is below degenerate_ratio × the largest (degenerate_info > 0: or below degenerate_info × count,
// the system's associated pixels); with motion_prior > 0, H + κI and b + κδ (κ =
// motion_prior × the largest eigenvalue, δ the estimate's deviation from the prediction) pull it
// toward the prediction. Non-finite when the system cannot be solved.
struct GaussNewtonStep {
  Eigen::Matrix<double, 6, 1> xi = Eigen::Matrix<double, 6, 1>::Zero();
  int weak = 0;               // directions left out
  double eigen_ratio = 0;     // smallest / largest eigenvalue of the system solved
  double weakest_info = 0;    // smallest eigenvalue / count
  Eigen::Matrix<double, 6, 1> weakest = Eigen::Matrix<double, 6, 1>::Zero();  // its eigenvector
  double weakest_prediction_sd = -1;  // √(vᵀ P v) along it (with prediction_covariance; else -1)
};
// prediction_max > 0: a direction that fails a test is left out only when prediction_covariance
// P is given and √(vᵀ P v) < prediction_max (TrackerConfig::degenerate_prediction_m); without P,
// none is.
GaussNewtonStep solve_step(const Eigen::Matrix<double, 6, 6>& H, const Eigen::Matrix<double, 6, 1>& b,
                           const Eigen::Matrix<double, 6, 1>& deviation, double degenerate_ratio, double motion_prior,
                           double degenerate_info = 0.0, double count = 0.0,
                           const Eigen::Matrix<double, 6, 6>* prediction_covariance = nullptr,
                           double prediction_max = 0.0);
// δ of TrackerConfig::motion_prior: the twist (t, ω) with twist_exp(δ) · from = to.
Eigen::Matrix<double, 6, 1> twist_between(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to);

// The rolling-shutter kernel input for a camera that moved from `previous` to `current`
// (camera-to-world) in dt seconds: that motion's twist per second times the readout, and the
// reference row fraction; zero motion for dt <= 0.
shader::IcpMotion rolling_shutter_motion(const Eigen::Isometry3d& previous, const Eigen::Isometry3d& current, double dt,
                                         float readout_s, float reference);

// Left-multiplied increment exp(ξ) for ξ = (t, ω) (rotation by the axis-angle ω).
Eigen::Isometry3d twist_exp(const Eigen::Matrix<double, 6, 1>& xi);
// The nearest proper rigid motion (rotation through a normalised quaternion): chained poses
// must stay orthonormal, or Isometry3d::inverse() (a transpose) amplifies the error per frame.
Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& pose);
glm::mat4 to_glm(const Eigen::Isometry3d& pose);
Eigen::Isometry3d to_eigen(const glm::mat4& m);

}  // namespace semap::slam
