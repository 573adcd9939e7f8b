// Tracking: the ICP reduction against its CPU reference, recovery of a known rigid motion
// between two analytic frames, and the real TUM pair against its ground-truth relative pose.
#include "slam/dense_slam.hpp"
#include "slam/icp_reduce.hpp"
#include "slam/intensity.hpp"
#include "slam/intensity_gradient.hpp"
#include "slam/normal_map.hpp"
#include "slam/preprocess.hpp"
#include "slam/tracker.hpp"
#include "slam/vertex_map.hpp"
#include "support/compare.hpp"
#include "support/data.hpp"
#include "support/gpu_fixture.hpp"
#include "synthetic_scene.hpp"

#include <Eigen/QR>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

namespace semap::shader {
#include "common/camera.glsl"
#include "common/tracking.glsl"
}  // namespace semap::shader

namespace semap::slam {
namespace {

using test::GpuTest;

double angle_deg(const Eigen::Isometry3d& t) { return Eigen::AngleAxisd(t.linear()).angle() * 180.0 / M_PI; }

std::size_t count_valid(const std::vector<float>& d) {
  std::size_t n = 0;
  for (float v : d) n += v > 0.1f && v < 8.0f;
  return n;
}

// Model maps of an exact frame in its own camera (what rendering the map at that pose gives).
void fill_model(RenderTarget& model, const test::SyntheticFrame& f) {
  const auto v = vertex_map_cpu(f.depth, model.size, model.intrinsics);
  model.vertices.upload(v);
  model.normals.upload(normal_map_cpu(v, model.size));
  model.gradient.upload(intensity_gradient_cpu(intensity_cpu(f.rgba, model.size, 1), model.size));
}

// Tracks `frame` once against the model maps of `model_frame` (rendered at model_pose), from `guess`.
TrackResult track_once(gpu::Context& ctx, ImageSize size, glm::vec4 k, const test::SyntheticFrame& model_frame,
                       const test::SyntheticFrame& frame, const PreprocessConfig& pc, const TrackerConfig& tc,
                       const Eigen::Isometry3d& model_pose, const Eigen::Isometry3d& guess,
                       const std::vector<Eigen::Matrix<double, 6, 1>>& prediction_errors = {}) {
  Preprocess pre(ctx, size, k, pc);
  RenderTarget model(ctx, size, k);
  fill_model(model, model_frame);
  Tracker tracker(ctx, tc);
  for (const auto& e : prediction_errors) tracker.observe_prediction_error(e);
  pre.upload(frame.depth, frame.rgba);
  gpu::CommandStream s(ctx);
  s.begin();
  pre.record(s);
  return track_frame(tracker, s, pre, model, model_pose, guess, count_valid(frame.depth));
}

TEST_F(GpuTest, IcpReduceMatchesReference) {
  const ImageSize size{127, 61};
  const glm::vec4 k{110.0f, 110.0f, 63.0f, 30.0f};
  const auto a = test::render_synthetic(size.width, size.height, k, test::synthetic_pose(0, 0, 0, 0, 0));
  const auto b = test::render_synthetic(size.width, size.height, k, test::synthetic_pose(0.03, -0.01, 0.02, 2, -1));
  Preprocess pre(ctx(), size, k);
  RenderTarget model(ctx(), size, k);
  fill_model(model, a);
  // Confidences 0.25-4 in a pattern, for the confidence-weighted reduction (conf_full 2).
  std::vector<glm::vec4> colors(size.pixels());
  for (std::size_t j = 0; j < colors.size(); ++j) colors[j] = glm::vec4(0.5f, 0.5f, 0.5f, 0.25f * float(1 + (j * 7) % 16));
  model.colors.upload(colors);
  pre.upload(b.depth, b.rgba);
  gpu::TypedBuffer<float> sums(ctx(), kIcpRowFloats, "sums"), again(ctx(), kIcpRowFloats, "sums again");
  const double fl0_pixels = double(pre.level(0).size.pixels());
  // Plain, confidence-weighted, a tight association distance alone and growing with depth, and
  // Student-t weights on both terms with their own scales (IcpParams::robust).
  // And the rolling-shutter correction (IcpMotion: a twist of 2.9°, 1.7°, 0.6° and 8, -5, 3 mm
  // per readout, the pose's time at 30 % of the readout).
  struct Variant {
    float conf_full, dist_ref_depth, max_dist;
    glm::vec4 robust;
    bool rolling = false;
  };
  const shader::IcpMotion motion{.omega = glm::vec4(0.05f, -0.03f, 0.01f, 0.3f),
                                 .velocity = glm::vec4(0.008f, -0.005f, 0.003f, 0.0f)};
  std::array<std::array<double, kIcpRowFloats>, 6> level0{};
  const std::array<Variant, 6> variants{{{0.0f, 0.0f, 0.2f, glm::vec4(0.0f)},
                                         {2.0f, 0.0f, 0.2f, glm::vec4(0.0f)},
                                         {0.0f, 0.0f, 0.012f, glm::vec4(0.0f)},
                                         {0.0f, 0.5f, 0.012f, glm::vec4(0.0f)},
                                         {0.0f, 0.0f, 0.2f, glm::vec4(5.0f, 0.02f, 3.0f, 0.0f)},
                                         {0.0f, 0.0f, 0.2f, glm::vec4(0.0f), true}}};
  // Each case through both variants: texel-buffer reads (chosen here: every map fits the
  // device's texel limit) and storage-buffer reads (forced), each against the same reference.
  for (const gpu::MapReads reads : {gpu::MapReads::automatic, gpu::MapReads::storage}) {
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const auto [conf_full, dist_ref_depth, max_dist, robust, rolling] = variants[v];
    IcpReduce reduce(ctx(), 0.1f, conf_full, dist_ref_depth, 64, reads, rolling);
    const std::string variant = std::string(rolling ? "slam/icp_reduce_rs" : "slam/icp_reduce") +
                                (reads == gpu::MapReads::storage ? "" : "_texels");
    for (std::uint32_t level = 0; level < 2; ++level) {
      const FrameLevel& fl = pre.level(level);
      shader::IcpParams p{.frame_to_model = to_glm(test::synthetic_pose(0.02, 0, 0.01, 1, 0)),
                          .robust = robust,
                          .model_intrinsics = k,
                          .width = fl.size.width,
                          .height = fl.size.height,
                          .model_width = size.width,
                          .model_height = size.height,
                          .max_dist = max_dist,
                          .min_normal_cos = 0.7f,
                          .huber = 0.01f,
                          .rgb_weight = 0.5f};
      sums.poison();
      again.poison();
      gpu::CommandStream s(ctx());
      s.begin();
      pre.record(s);
      const IcpModel m{model.vertices, model.normals, model.gradient, model.colors, size};
      reduce.record(s, {fl.vertices, fl.normals, fl.intensity, fl.size}, m, p, sums, 0, motion);
      // A second dispatch in the same recording: the kernel's count of finished groups was reset
      // (and the motion is in a slot of its own).
      reduce.record(s, {fl.vertices, fl.normals, fl.intensity, fl.size}, m, p, again, 0, motion);
      s.submit();
      s.wait();
      ASSERT_EQ(reduce.last_kernel(), variant);
      EXPECT_EQ(again.download(), sums.download()) << "the same reduction twice in one recording";
      const auto fv = fl.vertices.download(), fn = fl.normals.download();
      const auto fi = fl.intensity.download();
      const auto mv = model.vertices.download(), mn = model.normals.download(), mg = model.gradient.download();
      const auto expected = icp_reduce_cpu({fv, fn, fi, fl.size}, {mv, mn, mg, colors, size}, p, 0.1f, conf_full,
                                           dist_ref_depth, rolling ? &motion : nullptr);
      const auto got = sums.download();
      const std::vector<double> actual(got.begin(), got.end());
      // (The tight distance leaves few associations at the coarse level; some must remain.)
      EXPECT_GT(expected[28], max_dist > 0.1f ? fl.size.pixels() / 4.0 : 0.0)
          << "too few associations to be a meaningful test";
      EXPECT_EQ(actual[28], expected[28]) << "inlier counts are exact";
      EXPECT_EQ(actual[30], expected[30]) << "photometric counts are exact";
      EXPECT_NEAR(actual[29], expected[29], 1e-4 * (1.0 + std::abs(expected[29])))
          << variant << ", level " << level << ", case " << v;
      EXPECT_TRUE(test::nmse_below(actual, std::vector<double>(expected.begin(), expected.end()), 1e-9))
          << variant << ", level " << level << ", case " << v;
      if (level == 0) level0[v] = expected;
    }
  }
  }
  EXPECT_GT(level0[2][28], fl0_pixels / 50.0);
  // The weights reach the sums: the same associations, smaller normal equations.
  EXPECT_EQ(level0[1][28], level0[0][28]);
  EXPECT_LT(level0[1][0], 0.9 * level0[0][0]) << "confidence weights left JᵀWJ as it was";
  // The tight distance rejects associations, the depth-grown one takes some of them back.
  EXPECT_LT(level0[2][28], 0.9 * level0[0][28]);
  EXPECT_GT(level0[3][28], 1.1 * level0[2][28]) << "the association distance did not grow with depth";
  // The photometric sums are there, and the Student-t weights reach both terms' sums.
  EXPECT_GT(level0[0][30], fl0_pixels / 10.0);
  EXPECT_GT(level0[0][29], 0.0);
  EXPECT_EQ(level0[4][28], level0[0][28]);
  EXPECT_EQ(level0[4][30], level0[0][30]);
  EXPECT_LT(level0[4][27], 0.9 * level0[0][27]) << "the ICP term's t weights left Σ w r² as it was";
  EXPECT_LT(level0[4][29], 0.9 * level0[0][29]) << "the photometric term's t weights left Σ w r² as it was";
  EXPECT_NE(level0[4][0], level0[0][0]);
  // The correction moves the points: other residuals, other rows (Jᵀr), other associations.
  EXPECT_NE(level0[5][28], level0[0][28]);
  EXPECT_GT(std::abs(level0[5][21] - level0[0][21]), 1e-3 * std::abs(level0[0][21]));
  EXPECT_NE(level0[5][27], level0[0][27]);
}

// The rolling-shutter motion from two poses: the twist of previous⁻¹ · current per second times
// the readout.
TEST(RollingShutter, MotionIsTheTwistPerReadout) {
  const Eigen::Isometry3d a = test::synthetic_pose(0.1, 0.2, 0.3, 10, 5);
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.linear() = Eigen::AngleAxisd(0.06, Eigen::Vector3d(0.0, 0.8, 0.6)).toRotationMatrix();
  step.translation() = Eigen::Vector3d(0.01, -0.02, 0.004);
  const shader::IcpMotion m = rolling_shutter_motion(a, a * step, 0.04, 0.03f, 0.5f);
  EXPECT_NEAR(m.omega.x, 0.0, 1e-7);
  EXPECT_NEAR(m.omega.y, 0.06 * 0.8 * 0.75, 1e-6);
  EXPECT_NEAR(m.omega.z, 0.06 * 0.6 * 0.75, 1e-6);
  EXPECT_EQ(m.omega.w, 0.5f);
  EXPECT_NEAR(m.velocity.x, 0.0075, 1e-7);
  EXPECT_NEAR(m.velocity.y, -0.015, 1e-7);
  EXPECT_NEAR(m.velocity.z, 0.003, 1e-7);
  const shader::IcpMotion none = rolling_shutter_motion(a, a * step, 0.0, 0.03f, 0.25f);
  EXPECT_EQ(none.omega, glm::vec4(0.0f, 0.0f, 0.0f, 0.25f));
  EXPECT_EQ(none.velocity, glm::vec4(0.0f));
  // A point of the reference row stays; one a readout later moves by the twist.
  const glm::vec3 p(0.2f, -0.1f, 1.5f);
  EXPECT_EQ(shader::rolling_shutter_point(p, 0.0f, glm::vec3(m.omega), glm::vec3(m.velocity)), p);
  const glm::vec3 q = shader::rolling_shutter_point(p, 1.0f, glm::vec3(m.omega), glm::vec3(m.velocity));
  const glm::vec3 want = p + glm::cross(glm::vec3(m.omega), p) + glm::vec3(m.velocity);
  EXPECT_NEAR(glm::length(q - want), 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(shader::rolling_shutter_offset(0, 240, 0.5f), 0.5f / 240.0f - 0.5f);
  EXPECT_NEAR(shader::rolling_shutter_offset(239, 240, 1.0f), -0.5f / 240.0f, 1e-6f);
}

// A frame from a rolling-shutter camera turning at 120°/s (each row ray cast at its own pose over
// a 30 ms readout, the frame's time at the middle row), tracked against a global-shutter model of
// the frame before: the correction finds the middle row's pose; without it the skew biases the
// estimate.
TEST_F(GpuTest, RollingShutterCorrectionRecoversTheSkewedFramesPose) {
  const ImageSize size{320, 240};
  const glm::vec4 k{262.5f, 262.5f, 159.5f, 119.5f};
  const double dt = 1.0 / 30.0, readout = 0.03;
  // 120°/s of yaw, 60°/s of pitch and 0.3 m/s sideways.
  const auto pose = [](double t) { return test::synthetic_pose(0.3 * t, -0.05, 0.1 + 0.1 * t, 120.0 * t, 60.0 * t); };
  const Eigen::Isometry3d pose_a = pose(0.0), pose_b = pose(dt);
  const auto a = test::render_synthetic(size.width, size.height, k, pose_a);
  const auto b = test::render_synthetic_rows(size.width, size.height, k,
                                             [&](double row) { return pose(dt + (row - 0.5) * readout); });
  PreprocessConfig pc;
  pc.bilateral = false;
  const auto track = [&](float readout_s) {
    Preprocess pre(ctx(), size, k, pc);
    RenderTarget model(ctx(), size, k);
    fill_model(model, a);
    TrackerConfig tc;
    tc.rolling_shutter_readout_s = readout_s;
    Tracker tracker(ctx(), tc);
    tracker.set_motion_reference(pose_a, dt);
    pre.upload(b.depth, b.rgba);
    gpu::CommandStream s(ctx());
    s.begin();
    pre.record(s);
    // From the constant-velocity guess a tracker would have (the true motion).
    return track_frame(tracker, s, pre, model, pose_a, pose_b, count_valid(b.depth));
  };
  const TrackResult corrected = track(float(readout)), plain = track(0.0f);
  ASSERT_TRUE(corrected.ok) << corrected.failure;
  ASSERT_TRUE(plain.ok) << plain.failure;
  const Eigen::Isometry3d err_c = pose_b.inverse() * corrected.pose, err_p = pose_b.inverse() * plain.pose;
  std::printf("rolling shutter 30 ms at 120 deg/s: corrected %.2f mm %.3f deg, uncorrected %.2f mm %.3f deg\n",
              1e3 * err_c.translation().norm(), angle_deg(err_c), 1e3 * err_p.translation().norm(), angle_deg(err_p));
  EXPECT_LT(err_c.translation().norm(), 1.5e-3);
  EXPECT_LT(angle_deg(err_c), 0.05);
  EXPECT_GT(err_p.translation().norm() + 0.02 * angle_deg(err_p),
            3.0 * (err_c.translation().norm() + 0.02 * angle_deg(err_c)))
      << "the skew did not matter: not a test of the correction";
}

// The Student-t weight (common/tracking.glsl): 1 at r = 0, ν / (ν + 1) at one scale, falling as
// ν σ² / r² far out; robust_weight with ν = 0 is the Huber weight. And the scale's fixed point:
// residuals at ±a give σ² = (ν+1)/ν · a² w(a; σ), solved by σ = a.
TEST(IcpReduceCpu, StudentTWeight) {
  EXPECT_FLOAT_EQ(shader::student_t_weight(0.0f, 0.01f, 5.0f), 1.0f);
  EXPECT_FLOAT_EQ(shader::student_t_weight(0.01f, 0.01f, 5.0f), 5.0f / 6.0f);
  EXPECT_FLOAT_EQ(shader::student_t_weight(-0.01f, 0.01f, 5.0f), 5.0f / 6.0f);
  EXPECT_NEAR(shader::student_t_weight(1.0f, 0.01f, 5.0f), 5.0f * 1e-4f, 1e-6f);
  EXPECT_FLOAT_EQ(shader::robust_weight(0.03f, 0.01f, 0.0f), shader::huber_weight(0.03f, 0.01f));
  EXPECT_FLOAT_EQ(shader::robust_weight(0.03f, 0.01f, 3.0f), shader::student_t_weight(0.03f, 0.01f, 3.0f));
  const float a = 0.004f, nu = 5.0f;
  float sigma = 0.02f;
  for (int i = 0; i < 60; ++i) sigma = std::sqrt((nu + 1) / nu * a * a * shader::student_t_weight(a, sigma, nu));
  EXPECT_NEAR(sigma, a, 1e-6f);
}

// The CPU reference's confidence weight, against the unweighted sums: surfels at or above
// conf_full count fully, a model of confidence conf_full / 4 everywhere scales every sum of the
// normal equations by 1/4 (and leaves the residual and the inlier count alone).
TEST(IcpReduceCpu, ConfidenceWeights) {
  const ImageSize size{64, 48};
  const glm::vec4 k{60.0f, 60.0f, 31.5f, 23.5f};
  const auto a = test::render_synthetic(size.width, size.height, k, test::synthetic_pose(0, 0, 0, 0, 0));
  const auto b = test::render_synthetic(size.width, size.height, k, test::synthetic_pose(0.01, -0.01, 0.01, 1, -1));
  const auto mv = vertex_map_cpu(a.depth, size, k), mn = normal_map_cpu(mv, size);
  const auto mg = intensity_gradient_cpu(intensity_cpu(a.rgba, size, 1), size);
  const auto fv = vertex_map_cpu(b.depth, size, k), fn = normal_map_cpu(fv, size);
  const auto fi = intensity_cpu(b.rgba, size, 1);
  const shader::IcpParams p{.frame_to_model = glm::mat4(1.0f),
                            .robust = glm::vec4(0.0f),
                            .model_intrinsics = k,
                            .width = size.width,
                            .height = size.height,
                            .model_width = size.width,
                            .model_height = size.height,
                            .max_dist = 0.1f,
                            .min_normal_cos = 0.8f,
                            .huber = 0.01f,
                            .rgb_weight = 0.2f};
  const auto plain = icp_reduce_cpu({fv, fn, fi, size}, {mv, mn, mg, {}, size}, p, 0.1f);
  ASSERT_GT(plain[28], size.pixels() / 4.0);
  std::vector<glm::vec4> conf(size.pixels(), glm::vec4(0.0f, 0.0f, 0.0f, 3.0f));
  const auto full = icp_reduce_cpu({fv, fn, fi, size}, {mv, mn, mg, conf, size}, p, 0.1f, 3.0f);
  for (std::size_t i = 0; i < kIcpRowFloats; ++i) EXPECT_DOUBLE_EQ(full[i], plain[i]) << i;
  for (auto& c : conf) c.w = 0.75f;
  const auto quarter = icp_reduce_cpu({fv, fn, fi, size}, {mv, mn, mg, conf, size}, p, 0.1f, 3.0f);
  for (std::size_t i = 0; i < 27; ++i) EXPECT_NEAR(quarter[i], 0.25 * plain[i], 1e-9 * (1 + std::abs(plain[i]))) << i;
  EXPECT_DOUBLE_EQ(quarter[27], plain[27]);
  EXPECT_DOUBLE_EQ(quarter[28], plain[28]);
  EXPECT_THROW(icp_reduce_cpu({fv, fn, fi, size}, {mv, mn, mg, {}, size}, p, 0.1f, 3.0f), std::invalid_argument);
}

// Independent reference: the motion that made frame B from the same analytic scene.
TEST_F(GpuTest, TrackerRecoversKnownRigidMotion) {
  const ImageSize size{320, 240};
  const glm::vec4 k{262.5f, 262.5f, 159.5f, 119.5f};
  const Eigen::Isometry3d pose_a = test::synthetic_pose(0.1, -0.1, 0.2, 5, -3);
  const Eigen::Isometry3d motion = test::synthetic_pose(0.025, -0.012, 0.018, 1.5, -0.8);
  const Eigen::Isometry3d pose_b = pose_a * motion;
  const auto a = test::render_synthetic(size.width, size.height, k, pose_a);
  const auto b = test::render_synthetic(size.width, size.height, k, pose_b);
  for (const float rgb_weight : {0.0f, 0.05f}) {
    PreprocessConfig pc;
    pc.bilateral = false;  // exact depth: the filter would only blur it
    TrackerConfig tc;
    tc.rgb_weight = rgb_weight;
    const auto r = track_once(ctx(), size, k, a, b, pc, tc, pose_a, pose_a);
    EXPECT_TRUE(r.ok) << r.failure;
    const Eigen::Isometry3d err = pose_b.inverse() * r.pose;
    EXPECT_LT(err.translation().norm(), 1e-3) << "rgb weight " << rgb_weight;
    EXPECT_LT(angle_deg(err), 0.1) << "rgb weight " << rgb_weight;
  }
  // Student-t weights with scales from the residuals, the association distance from the ICP scale
  // (TrackerConfig::icp_t_nu, photometric_t_nu, gate_sigmas): exact depth, so the ICP scale
  // falls to its lower bound and the gate to that many scales, and the motion is still found.
  PreprocessConfig pc;
  pc.bilateral = false;
  TrackerConfig tc;
  tc.rgb_weight = 0.05f;
  tc.icp_t_nu = 5.0f;
  tc.photometric_t_nu = 5.0f;
  tc.gate_sigmas = 6.0f;
  const auto r = track_once(ctx(), size, k, a, b, pc, tc, pose_a, pose_a);
  EXPECT_TRUE(r.ok) << r.failure;
  const Eigen::Isometry3d err = pose_b.inverse() * r.pose;
  EXPECT_LT(err.translation().norm(), 1e-3);
  EXPECT_LT(angle_deg(err), 0.1);
  EXPECT_FLOAT_EQ(float(r.icp_scale_m), tc.icp_scale_min_m);
  EXPECT_FLOAT_EQ(float(r.gate_m), tc.gate_sigmas * tc.icp_scale_min_m);
  EXPECT_LT(r.photometric_scale, tc.photometric_huber) << "the photometric scale did not follow its residuals";
  EXPECT_GE(r.photometric_scale, tc.photometric_scale_min);
}

// Every pyramid level on its own must agree with the full-resolution model of the same frame:
// a frame tracked against itself stays where it is. (Coarse levels built by averaging depths
// drifted 9 mm away on this scene; slam/vertex_pyramid.)
TEST_F(GpuTest, EachPyramidLevelAloneKeepsAFrameOnItself) {
  const ImageSize size{320, 240};
  const glm::vec4 k{262.5f, 262.5f, 159.5f, 119.5f};
  const Eigen::Isometry3d pose = test::synthetic_pose(0.1, -0.1, 0.2, 5, -3);
  const auto f = test::render_synthetic(size.width, size.height, k, pose);
  // The geometry of every level, and the photometric term where frame and model intensity have
  // the same resolution (level 0; coarser levels compare block-averaged frame intensity with the
  // full-resolution model, TrackerConfig::photometric_levels).
  for (int level = 0; level < 3; ++level)
    for (const float rgb_weight : {0.0f, 0.2f}) {
      if (level > 0 && rgb_weight > 0) continue;
      TrackerConfig tc;
      tc.iterations = {0, 0, 0};
      tc.iterations[level] = 10;
      tc.rgb_weight = rgb_weight;
      // To the level's own minimum: the default test stops a level once a step is under 0.1 mm,
      // which at level 2 alone leaves 0.51 mm here (the finer levels take it on in the schedule).
      tc.convergence = 1e-6;
      const auto r = track_once(ctx(), size, k, f, f, {}, tc, pose, pose);
      const Eigen::Isometry3d err = pose.inverse() * r.pose;
      EXPECT_LT(err.translation().norm(), 0.5e-3) << "level " << level << ", rgb weight " << rgb_weight;
      EXPECT_LT(angle_deg(err), 0.02) << "level " << level << ", rgb weight " << rgb_weight;
    }
}

// Chained poses stay rigid: a static camera tracked frame after frame, each time from the
// previous result, stays put. (Without re-orthonormalising, rounding in the rotation tripled per
// frame and the chain broke down after ~25 frames on every sequence.)
TEST_F(GpuTest, ChainedTrackingOfAStaticCameraStaysRigid) {
  const ImageSize size{160, 120};
  const glm::vec4 k{131.25f, 131.25f, 79.5f, 59.5f};
  const Eigen::Isometry3d truth = test::synthetic_pose(0.1, -0.1, 0.2, 25, -13);  // a rotation far from identity
  const auto f = test::render_synthetic(size.width, size.height, k, truth);
  PreprocessConfig pc;
  pc.bilateral = false;
  Preprocess pre(ctx(), size, k, pc);
  RenderTarget model(ctx(), size, k);
  fill_model(model, f);
  TrackerConfig tc;
  tc.iterations = {2, 1, 1};
  Tracker tracker(ctx(), tc);
  pre.upload(f.depth, f.rgba);
  Eigen::Isometry3d pose = truth;
  for (int frame = 0; frame < 40; ++frame) {
    gpu::CommandStream s(ctx());
    s.begin();
    pre.record(s);
    pose = track_frame(tracker, s, pre, model, pose, pose, count_valid(f.depth)).pose;
  }
  const Eigen::Isometry3d err = truth.inverse() * pose;
  EXPECT_LT(err.translation().norm(), 0.5e-3);
  EXPECT_LT(angle_deg(err), 0.02);
  EXPECT_LT((pose.linear().transpose() * pose.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(Orthonormalized, ReturnsTheNearestRotation) {
  Eigen::Isometry3d p = test::synthetic_pose(0.3, 0.1, -0.2, 40, 20);
  const Eigen::Isometry3d clean = p;
  p.linear() *= 1.0 + 1e-5;
  p.linear()(0, 1) += 1e-6;
  const Eigen::Isometry3d q = orthonormalized(p);
  EXPECT_LT((q.linear().transpose() * q.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_LT((q.linear() - clean.linear()).norm(), 1e-5);
  EXPECT_EQ(q.translation(), clean.translation());
}

Eigen::Isometry3d read_tum_pose(const std::filesystem::path& file) {
  std::ifstream in(file);
  double tx, ty, tz, qx, qy, qz, qw;
  in >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  p.translation() = Eigen::Vector3d(tx, ty, tz);
  return p;
}

struct RgbdImage {
  std::vector<float> depth;
  std::vector<std::uint32_t> rgba;
};

RgbdImage read_tum_frame(const std::filesystem::path& dir, const std::string& which) {
  const cv::Mat d = cv::imread((dir / ("dep_" + which + ".png")).string(), cv::IMREAD_UNCHANGED);
  cv::Mat bgr = cv::imread((dir / ("img_" + which + ".png")).string(), cv::IMREAD_COLOR);
  RgbdImage f;
  if (d.empty() || bgr.empty()) return f;
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  f.depth.resize(d.total());
  for (std::size_t i = 0; i < d.total(); ++i) f.depth[i] = d.at<std::uint16_t>(int(i)) / 5000.0f;
  f.rgba = pack_rgba({rgb.data, rgb.total() * 3});
  return f;
}

// Fast rotation (issue 14): the whole loop (map, model maps rendered at the last pose, the
// constant-velocity guess) on a camera that turns 8° per frame about a fixed axis through its
// centre, tilted from the vertical (yaw with roll and pitch); the first step starts 8° off. Every
// step's tracked rotation must be within 0.2° of the true one.
TEST_F(GpuTest, ChainedEightDegreeRotationsAreTrackedFrameByFrame) {
  const ImageSize size{320, 240};
  const glm::vec4 k{262.5f, 262.5f, 159.5f, 119.5f};
  const Eigen::Isometry3d start = test::synthetic_pose(0.1, -0.1, 0.3, -30, 5);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.25, 1.0, 0.35).normalized();  // camera frame
  const double step_deg = 8.0;
  // Also with the tracking model drawn at the predicted pose (SlamConfig::render_at_prediction),
  // which must then be where model_pose() says: this frame's pose moved on by this frame's motion.
  for (const bool predicted : {false, true}) {
    SlamConfig config;
    config.render_at_prediction = predicted;
    DenseSlam slam(ctx(), size, k, config, start);
    Eigen::Isometry3d truth_prev = start, est_prev = start;
    for (int i = 0; i < 9; ++i) {
      Eigen::Isometry3d truth = start;
      truth.linear() = start.linear() * Eigen::AngleAxisd(i * step_deg * M_PI / 180.0, axis).toRotationMatrix();
      const auto f = test::render_synthetic(size.width, size.height, k, truth);
      const auto r = slam.process(f.depth, f.rgba, std::nullopt, i / 30.0);
      ASSERT_TRUE(r.tracked) << "frame " << i << ": " << r.tracking.failure;
      if (i > 0) {
        const Eigen::Isometry3d err = (truth_prev.inverse() * truth).inverse() * (est_prev.inverse() * r.pose);
        EXPECT_LT(angle_deg(err), 0.2) << "frame " << i << (predicted ? ", model at the prediction" : "");
        EXPECT_LT(err.translation().norm(), 0.005) << "frame " << i << (predicted ? ", model at the prediction" : "");
        const Eigen::Isometry3d expected_model = predicted ? r.pose * (est_prev.inverse() * r.pose) : r.pose;
        const Eigen::Isometry3d off = expected_model.inverse() * slam.model_pose();
        EXPECT_LT(angle_deg(off), 1e-6) << "frame " << i;
        EXPECT_LT(off.translation().norm(), 1e-9) << "frame " << i;
      }
      truth_prev = truth;
      est_prev = r.pose;
    }
    EXPECT_EQ(slam.failures(), 0u);
  }
}

// Two 160×120 synthetic frames a small motion apart: frame a at pose a, frame b at pose b.
struct FramePair {
  ImageSize size{160, 120};
  glm::vec4 k{131.25f, 131.25f, 79.5f, 59.5f};
  Eigen::Isometry3d a = test::synthetic_pose(0.1, -0.1, 0.2, 5, -3);
  Eigen::Isometry3d b = a * test::synthetic_pose(0.02, -0.01, 0.015, 3, -2);
  decltype(test::render_synthetic(0, 0, k, a)) fa = test::render_synthetic(size.width, size.height, k, a);
  decltype(fa) fb = test::render_synthetic(size.width, size.height, k, b);
};

// DenseSlam::set_motion_guess (bench_slam --gt-motion-guess): the next frame starts where the
// guess says and only that frame. A guess turned 90° away loses the frame (no recovery here);
// the same frame again, without a guess, starts from the last good pose and is tracked.
TEST_F(GpuTest, MotionGuessStartsTheNextFrameOnly) {
  const FramePair pair;
  const auto& [size, k, a, b, fa, fb] = pair;
  SlamConfig config;
  config.recover = false;
  DenseSlam slam(ctx(), size, k, config, a);
  slam.process(fa.depth, fa.rgba);
  slam.set_motion_guess(test::synthetic_pose(0, 0, 0, 90, 0));
  const auto lost = slam.process(fb.depth, fb.rgba);
  EXPECT_FALSE(lost.tracked) << "tracked from a guess 90 degrees away";
  const auto r = slam.process(fb.depth, fb.rgba);
  ASSERT_TRUE(r.tracked) << r.tracking.failure;
  const Eigen::Isometry3d err = b.inverse() * r.pose;
  EXPECT_LT(err.translation().norm(), 2e-3);
  EXPECT_LT(angle_deg(err), 0.1);
}

// The colour joins tracking only where the depth is registered to it (SlamConfig::
// depth_registered, from io::FrameSource): an unregistered source tracks exactly as the
// geometry-only tracker does, whatever the photometric weight says, and the registered one not.
TEST_F(GpuTest, UnregisteredDepthTracksOnGeometryAlone) {
  const FramePair pair;
  const auto& [size, k, a, b, fa, fb] = pair;
  const auto track = [&](bool registered, float rgb_weight) {
    SlamConfig config;
    config.depth_registered = registered;
    config.tracker.rgb_weight = rgb_weight;
    DenseSlam slam(ctx(), size, k, config, a);
    EXPECT_EQ(slam.config().tracker.rgb_weight, registered ? rgb_weight : 0.0f);
    EXPECT_EQ(slam.config().recovery.rgb_weight, registered ? SlamConfig{}.recovery.rgb_weight : 0.0f);
    slam.process(fa.depth, fa.rgba);
    const auto r = slam.process(fb.depth, fb.rgba);
    EXPECT_TRUE(r.tracked) << r.tracking.failure;
    return r.pose;
  };
  const Eigen::Isometry3d geometry = track(true, 0.0f), unregistered = track(false, 0.2f), registered = track(true, 0.2f);
  EXPECT_TRUE(unregistered.isApprox(geometry, 1e-12));
  EXPECT_FALSE(registered.isApprox(geometry, 1e-9)) << "the photometric term changes nothing here: no test";
  EXPECT_LT((b.inverse() * unregistered).translation().norm(), 2e-3);
}

// The degeneracy-aware solve is on by default where tracking has a photometric term and off on
// geometry alone (TrackerConfig::degenerate_info, SlamConfig::degenerate_without_photometric):
// unregistered depth, or a photometric weight of 0, leaves both trackers with the plain solve.
TEST(EffectiveConfig, DegenerateSolveNeedsThePhotometricTerm) {
  ASSERT_GT(TrackerConfig{}.degenerate_info, 0.0) << "the solve is no longer on by default: update this test";
  const auto effective = [](bool registered, float rgb_weight, bool without_photometric) {
    SlamConfig c;
    c.depth_registered = registered;
    c.tracker.rgb_weight = c.recovery.rgb_weight = rgb_weight;
    c.tracker.degenerate_ratio = c.recovery.degenerate_ratio = 1e-3;
    c.degenerate_without_photometric = without_photometric;
    return effective_config(c);
  };
  const SlamConfig registered = effective(true, 0.2f, false);
  EXPECT_EQ(registered.tracker.degenerate_info, TrackerConfig{}.degenerate_info);
  EXPECT_EQ(registered.recovery.degenerate_info, TrackerConfig{}.degenerate_info);
  EXPECT_EQ(registered.tracker.degenerate_ratio, 1e-3);
  for (const SlamConfig& off : {effective(false, 0.2f, false), effective(true, 0.0f, false)})
    for (const TrackerConfig* t : {&off.tracker, &off.recovery}) {
      EXPECT_EQ(t->rgb_weight, 0.0f);
      EXPECT_EQ(t->degenerate_info, 0.0);
      EXPECT_EQ(t->degenerate_ratio, 0.0);
    }
  const SlamConfig forced = effective(false, 0.2f, true);
  EXPECT_EQ(forced.tracker.rgb_weight, 0.0f);
  EXPECT_EQ(forced.tracker.degenerate_info, TrackerConfig{}.degenerate_info);
  EXPECT_EQ(forced.recovery.degenerate_ratio, 1e-3);
}

// A frame whose first attempt fails is tried again (SlamConfig::recover) and, recovered, counted
// as such rather than as a failure. The first attempt is made to fail by giving it no iterations
// (no associations: "too few inliers"); the recovery tracker has its own.
TEST_F(GpuTest, AFailedFrameIsRecoveredAndCounted) {
  const FramePair pair;
  const auto& [size, k, a, b, fa, fb] = pair;
  for (const bool recover : {true, false}) {
    SlamConfig config;
    config.tracker.iterations = {0, 0, 0};
    config.recover = recover;
    DenseSlam slam(ctx(), size, k, config, a);
    slam.process(fa.depth, fa.rgba);
    const auto r = slam.process(fb.depth, fb.rgba);
    EXPECT_EQ(r.tracked, recover) << r.tracking.failure;
    EXPECT_EQ(r.recovered, recover);
    EXPECT_EQ(slam.recoveries(), recover ? 1u : 0u);
    EXPECT_EQ(slam.failures(), recover ? 0u : 1u);
    if (recover) {
      const Eigen::Isometry3d err = b.inverse() * r.pose;
      EXPECT_LT(err.translation().norm(), 2e-3);
      EXPECT_LT(angle_deg(err), 0.1);
    } else {
      EXPECT_TRUE(r.pose.isApprox(a, 1e-12)) << "a failed frame keeps the last good pose";
    }
  }
}

// The degeneracy-aware step (TrackerConfig::degenerate_ratio, motion_prior) on a system whose
// eigen-directions are known: an independent reference built from them.
TEST(SolveStep, KeepsThePredictionAlongWeakDirections) {
  // An orthonormal basis (a fixed random rotation of the axes) and eigenvalues spanning 1e-6..1.
  Eigen::Matrix<double, 6, 6> V = Eigen::Matrix<double, 6, 6>::Random();
  V = Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(V).householderQ();
  Eigen::Matrix<double, 6, 1> l;
  l << 1e-6, 3e-4, 0.05, 0.2, 0.5, 1.0;
  const Eigen::Matrix<double, 6, 6> H = V * l.asDiagonal() * V.transpose();
  const Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Random();
  const Eigen::Matrix<double, 6, 1> zero = Eigen::Matrix<double, 6, 1>::Zero();
  const auto plain = solve_step(H, b, zero, 0.0, 0.0);
  EXPECT_EQ(plain.weak, 0);
  EXPECT_NEAR((H * plain.xi + b).norm(), 0.0, 1e-6);
  EXPECT_NEAR(plain.eigen_ratio, 1e-6, 1e-9);
  EXPECT_NEAR(std::abs(plain.weakest.dot(V.col(0))), 1.0, 1e-6);
  for (const auto& [ratio, weak] : {std::pair{1e-3, 2}, {1e-5, 1}, {0.1, 3}}) {
    const auto step = solve_step(H, b, zero, ratio, 0.0);
    EXPECT_EQ(step.weak, weak) << ratio;
    for (int i = 0; i < 6; ++i) {
      // Along a weak direction the step is zero; along the others it is the full solve's.
      const double expected = i < weak ? 0.0 : -V.col(i).dot(b) / l(i);
      EXPECT_NEAR(V.col(i).dot(step.xi), expected, 1e-9 * std::max(1.0, std::abs(expected))) << ratio << " " << i;
    }
  }
  // The per-pixel information test: eigenvalue / count below degenerate_info.
  EXPECT_EQ(solve_step(H, b, zero, 0.0, 0.0, 1e-6, 100.0).weak, 1);
  EXPECT_EQ(solve_step(H, b, zero, 0.0, 0.0, 1e-3, 100.0).weak, 3);
  EXPECT_NEAR(solve_step(H, b, zero, 0.0, 0.0, 1e-3, 100.0).weakest_info, 1e-8, 1e-12);
  // The motion prior: κ = 0.01 × the largest eigenvalue toward the prediction. A deviation δ
  // along the weakest direction is taken back almost whole (the step is -δ there), along the
  // strongest hardly at all (its full data step).
  const Eigen::Matrix<double, 6, 1> dev = 0.01 * V.col(0) + 0.01 * V.col(5);
  const auto prior = solve_step(H, zero, dev, 0.0, 0.01);
  EXPECT_NEAR(V.col(0).dot(prior.xi), -0.01 * 0.01 / (0.01 + 1e-6), 1e-9);
  EXPECT_NEAR(V.col(5).dot(prior.xi), -0.01 * 0.01 / 1.01, 1e-9);
}

// The same system with a record of the prediction's error (TrackerConfig::degenerate_prediction_m):
// of two weak directions only the one along which the prediction has been good keeps it.
TEST(SolveStep, HoldsOnlyWhereThePredictionHasBeenGood) {
  Eigen::Matrix<double, 6, 6> V = Eigen::Matrix<double, 6, 6>::Random();
  V = Eigen::HouseholderQR<Eigen::Matrix<double, 6, 6>>(V).householderQ();
  Eigen::Matrix<double, 6, 1> l;
  l << 1e-6, 3e-4, 0.05, 0.2, 0.5, 1.0;
  const Eigen::Matrix<double, 6, 6> H = V * l.asDiagonal() * V.transpose();
  const Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Random();
  const Eigen::Matrix<double, 6, 1> zero = Eigen::Matrix<double, 6, 1>::Zero();
  // The prediction's error: 0.5 mm along the weakest direction, 8 mm along the second, 1 mm elsewhere.
  Eigen::Matrix<double, 6, 1> sd = Eigen::Matrix<double, 6, 1>::Constant(1e-3);
  sd(0) = 5e-4;
  sd(1) = 8e-3;
  const Eigen::Matrix<double, 6, 6> P = V * sd.cwiseAbs2().asDiagonal() * V.transpose();
  const double ratio = 1e-3;  // flags the two weakest
  ASSERT_EQ(solve_step(H, b, zero, ratio, 0.0).weak, 2);
  const auto step = solve_step(H, b, zero, ratio, 0.0, 0.0, 0.0, &P, 2e-3);
  EXPECT_EQ(step.weak, 1);
  EXPECT_NEAR(step.weakest_prediction_sd, 5e-4, 1e-9);
  EXPECT_NEAR(V.col(0).dot(step.xi), 0.0, 1e-9) << "the well-predicted weak direction moved";
  for (int i = 1; i < 6; ++i) {
    const double expected = -V.col(i).dot(b) / l(i);
    EXPECT_NEAR(V.col(i).dot(step.xi), expected, 1e-9 * std::max(1.0, std::abs(expected))) << i;
  }
  // With a looser bound both are held; without a record, neither.
  EXPECT_EQ(solve_step(H, b, zero, ratio, 0.0, 0.0, 0.0, &P, 1e-2).weak, 2);
  const auto no_record = solve_step(H, b, zero, ratio, 0.0, 0.0, 0.0, nullptr, 2e-3);
  EXPECT_EQ(no_record.weak, 0);
  EXPECT_EQ(no_record.weakest_prediction_sd, -1.0);
  EXPECT_NEAR((H * no_record.xi + b).norm(), 0.0, 1e-6);
}

// Two planes (a wall ahead and the floor below it) whose colour varies only across their
// intersection line: neither the geometry nor the intensity says anything about a translation
// along that line (x). A frame moved along it and in the other five directions, tracked from a
// guess that has the true x motion but none of the rest (the prediction is right where the data
// is blind): with the degeneracy-aware solve the estimate keeps the guess's x and recovers the
// rest; without it the x component follows the noise of the depth.
test::SyntheticFrame two_planes(ImageSize size, glm::vec4 k, const Eigen::Isometry3d& c2w, std::uint32_t noise_seed) {
  test::SyntheticFrame f;
  f.depth.assign(size.pixels(), 0.0f);
  f.rgba.assign(size.pixels(), 0u);
  std::mt19937 rng(noise_seed);
  std::normal_distribution<float> noise(0.0f, 0.002f);
  const double wall_z = 2.0, floor_y = 0.5;  // world: y down, z forward
  for (std::uint32_t v = 0; v < size.height; ++v)
    for (std::uint32_t u = 0; u < size.width; ++u) {
      const Eigen::Vector3d dc((u - k.z) / k.x, (v - k.w) / k.y, 1.0);
      const Eigen::Vector3d d = c2w.linear() * dc, o = c2w.translation();
      double t = d.z() > 1e-9 ? (wall_z - o.z()) / d.z() : INFINITY;
      bool floor = false;
      if (d.y() > 1e-9 && (floor_y - o.y()) / d.y() < t) t = (floor_y - o.y()) / d.y(), floor = true;
      if (!std::isfinite(t) || t <= 0) continue;
      const Eigen::Vector3d p = o + t * d;
      // Stripes across the intersection line: a function of y on the wall, of z on the floor.
      const double s = floor ? p.z() : p.y();
      const auto g = std::uint32_t(std::clamp(0.5 + 0.35 * std::sin(s * 25.0), 0.0, 1.0) * 255.0);
      const std::size_t i = std::size_t(v) * size.width + u;
      f.depth[i] = float(t) + (noise_seed ? noise(rng) : 0.0f);  // t is the camera depth (dc.z = 1)
      f.rgba[i] = g | g << 8 | g << 16 | 0xff000000u;
    }
  return f;
}

TEST_F(GpuTest, DegenerateDirectionKeepsThePrediction) {
  const ImageSize size{320, 240};
  const glm::vec4 k{262.5f, 262.5f, 159.5f, 119.5f};
  // Looking a little down at the floor so both planes fill the view.
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  a.linear() = Eigen::AngleAxisd(12.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = (Eigen::AngleAxisd(0.6 * M_PI / 180.0, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(-0.5 * M_PI / 180.0, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  motion.translation() = Eigen::Vector3d(0.0, 0.012, -0.015);
  Eigen::Isometry3d b = a * motion;
  b.translation().x() += 0.02;  // the unobservable part: world x, along the intersection line
  const auto fa = two_planes(size, k, a, 0), fb = two_planes(size, k, b, 7);
  Eigen::Isometry3d guess = a;
  guess.translation().x() = b.translation().x();  // the prediction is right along x only
  PreprocessConfig pc;
  TrackerConfig by_ratio, by_info;
  by_ratio.degenerate_ratio = 1e-3;
  by_info.degenerate_info = 0.015;
  TrackResult r;
  for (const TrackerConfig& on : {by_ratio, by_info}) {
    r = track_once(ctx(), size, k, fa, fb, pc, on, a, guess);
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_GE(r.weak_directions, 1) << "eigen ratio " << r.eigen_ratio << ", information " << r.weakest_info;
    EXPECT_GT(std::abs(r.weakest(0)), 0.9) << "the weakest direction is not the translation along x: " << r.weakest.transpose();
    EXPECT_NEAR(r.pose.translation().x(), b.translation().x(), 1e-3) << "moved off the prediction along the blind direction";
    Eigen::Vector3d off = (r.pose.translation() - b.translation());
    off.x() = 0;
    EXPECT_LT(off.norm(), 2e-3) << "the constrained translation was not recovered";
    EXPECT_LT(angle_deg(b.inverse() * r.pose), 0.1) << "the rotation was not recovered";
  }
  // With the test gated on the prediction's record (TrackerConfig::degenerate_prediction_m): a
  // record of small errors (≤ 0.5 mm, 0.03°) holds x as above; a record of 1 cm errors along x, as
  // a camera that jerks sideways leaves, and no record at all leave x to the data.
  TrackerConfig gated = by_info;
  gated.degenerate_prediction_m = 0.002;
  std::vector<Eigen::Matrix<double, 6, 1>> calm, jerky;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> small(-5e-4, 5e-4);
  for (int i = 0; i < 8; ++i) {
    Eigen::Matrix<double, 6, 1> e;
    for (int j = 0; j < 6; ++j) e(j) = small(rng);
    calm.push_back(e);
    e(0) = i % 2 ? 0.01 : -0.01;
    jerky.push_back(e);
  }
  const auto held = track_once(ctx(), size, k, fa, fb, pc, gated, a, guess, calm);
  ASSERT_TRUE(held.ok) << held.failure;
  EXPECT_GE(held.weak_directions, 1);
  EXPECT_GT(held.weakest_prediction_sd, 0.0);
  EXPECT_LT(held.weakest_prediction_sd, gated.degenerate_prediction_m);
  EXPECT_NEAR(held.pose.translation().x(), b.translation().x(), 1e-3) << "moved off the prediction along the blind direction";
  for (const auto& record : {jerky, std::vector<Eigen::Matrix<double, 6, 1>>{}}) {
    const auto solved = track_once(ctx(), size, k, fa, fb, pc, gated, a, guess, record);
    EXPECT_EQ(solved.weak_directions, 0) << "prediction sd along the weakest direction " << solved.weakest_prediction_sd;
    EXPECT_EQ(solved.weak_max, 0);
    if (!record.empty()) {
      EXPECT_GT(solved.weakest_prediction_sd, gated.degenerate_prediction_m);
    }
  }
  // Without it the blind direction follows the noise: the same frame, the same guess, the x
  // estimate lands farther from the prediction than the degeneracy-aware one (or the frame fails
  // as ill-conditioned).
  TrackerConfig plain_config;
  plain_config.degenerate_info = plain_config.degenerate_ratio = 0.0;
  const auto plain = track_once(ctx(), size, k, fa, fb, pc, plain_config, a, guess);
  EXPECT_EQ(plain.weak_directions, 0);
  EXPECT_LT(plain.eigen_ratio, by_ratio.degenerate_ratio);
  EXPECT_LT(plain.weakest_info, by_info.degenerate_info);
  if (plain.ok) {
    EXPECT_GT(std::abs(plain.pose.translation().x() - b.translation().x()),
              std::abs(r.pose.translation().x() - b.translation().x()) + 1e-3)
        << "the plain solve kept the prediction too: the scene is not degenerate enough for a test";
  }
}

// The real pair: track the second frame against the map of the first (started at its true pose).
TEST_F(GpuTest, RealTumPairMatchesGroundTruth) {
  SEMAP_NEEDS_DATA("tum-pairs/pair1");
  const auto dir = test::data_dir() / "tum-pairs" / "pair1";
  const auto prev = read_tum_frame(dir, "prev"), curr = read_tum_frame(dir, "curr");
  ASSERT_EQ(prev.depth.size(), 640u * 480u);
  ASSERT_EQ(curr.depth.size(), 640u * 480u);
  const Eigen::Isometry3d gt_prev = read_tum_pose(dir / "pose_prev.txt"), gt_curr = read_tum_pose(dir / "pose_curr.txt");
  SlamConfig config;
  config.map.capacity = 400'000;
  DenseSlam slam(ctx(), {640, 480}, {525.0f, 525.0f, 319.5f, 239.5f}, config, gt_prev);
  slam.process(prev.depth, prev.rgba);
  const auto r = slam.process(curr.depth, curr.rgba);
  ASSERT_TRUE(r.tracked) << r.tracking.failure;
  const Eigen::Isometry3d est_rel = gt_prev.inverse() * r.pose, gt_rel = gt_prev.inverse() * gt_curr;
  const Eigen::Isometry3d err = gt_rel.inverse() * est_rel;
  RecordProperty("translation_error_m", std::to_string(err.translation().norm()));
  EXPECT_LT(err.translation().norm(), 0.01) << "relative motion " << gt_rel.translation().norm() << " m";
  EXPECT_LT(angle_deg(err), 1.0) << "relative rotation " << angle_deg(gt_rel) << " deg";
  std::cerr << "[tum pair] error " << err.translation().norm() * 1000 << " mm, " << angle_deg(err)
            << " deg; inliers " << r.tracking.inlier_ratio << "\n";
}

// The ICP parameters both real-pair reduction tests use: the frame at `frame` against model maps
// of `model` pixels at the true motion, photometric term on.
shader::IcpParams real_pair_params(const Eigen::Isometry3d& rel, glm::vec4 k, ImageSize frame, ImageSize model) {
  return {.frame_to_model = to_glm(rel),
          .robust = glm::vec4(0.0f),
          .model_intrinsics = k,
          .width = frame.width,
          .height = frame.height,
          .model_width = model.width,
          .model_height = model.height,
          .max_dist = 0.1f,
          .min_normal_cos = 0.8f,
          .huber = 0.02f,
          .rgb_weight = 0.1f};
}

// slam/icp_reduce against its CPU reference on the real TUM pair (photometric term on): the
// model maps of the first frame, the second frame preprocessed on the device, at the true motion.
TEST_F(GpuTest, IcpReduceMatchesReferenceOnRealFrames) {
  SEMAP_NEEDS_DATA("tum-pairs/pair1");
  const auto dir = test::data_dir() / "tum-pairs" / "pair1";
  const auto prev = read_tum_frame(dir, "prev"), curr = read_tum_frame(dir, "curr");
  ASSERT_EQ(prev.depth.size(), 640u * 480u);
  const ImageSize size{640, 480};
  const glm::vec4 k{525.0f, 525.0f, 319.5f, 239.5f};
  const Eigen::Isometry3d rel = read_tum_pose(dir / "pose_prev.txt").inverse() * read_tum_pose(dir / "pose_curr.txt");
  RenderTarget model(ctx(), size, k);
  const auto mv = vertex_map_cpu(prev.depth, size, k);
  const auto mn = normal_map_cpu(mv, size);
  const auto mg = intensity_gradient_cpu(intensity_cpu(prev.rgba, size, 1), size);
  model.vertices.upload(mv);
  model.normals.upload(mn);
  model.gradient.upload(mg);
  Preprocess pre(ctx(), size, k);
  pre.upload(curr.depth, curr.rgba);
  gpu::TypedBuffer<float> sums(ctx(), kIcpRowFloats, "sums");
  const FrameLevel& fl = pre.level(0);
  const shader::IcpParams p = real_pair_params(rel, k, fl.size, size);
  // Both variants (640×480 fits lavapipe's texel limit, 2^27; Vulkan guarantees only 65,536).
  for (const gpu::MapReads reads : {gpu::MapReads::automatic, gpu::MapReads::storage}) {
    IcpReduce reduce(ctx(), 0.1f, 0.0f, 0.0f, 64, reads);
    sums.poison();
    gpu::CommandStream s(ctx());
    s.begin();
    pre.record(s);
    reduce.record(s, {fl.vertices, fl.normals, fl.intensity, fl.size},
                  {model.vertices, model.normals, model.gradient, model.colors, size}, p, sums);
    s.submit();
    s.wait();
    EXPECT_EQ(reduce.last_kernel(), reads == gpu::MapReads::storage ? "slam/icp_reduce" : "slam/icp_reduce_texels");
    const auto fv = fl.vertices.download(), fn = fl.normals.download();
    const auto fi = fl.intensity.download();
    const auto expected = icp_reduce_cpu({fv, fn, fi, fl.size}, {mv, mn, mg, {}, size}, p, 0.1f);
    const auto got = sums.download();
    const std::vector<double> actual(got.begin(), got.end());
    EXPECT_GT(expected[28], fl.size.pixels() / 4.0) << "too few associations to be a meaningful test";
    EXPECT_EQ(actual[28], expected[28]) << reduce.last_kernel() << ": inlier counts are exact";
    EXPECT_TRUE(test::nmse_below(actual, std::vector<double>(expected.begin(), expected.end()), 1e-9))
        << reduce.last_kernel();
  }
}

// The variant follows the device's texel limit: texel reads while both maps fit it, storage reads
// past it (a device with Vulkan's minimum, 65,536 texels, reads a 320×240 map through storage), and
// storage reads always when forced.
TEST_F(GpuTest, IcpReduceChoosesStorageReadsPastTheTexelLimit) {
  const std::uint32_t limit = ctx().limits().maxTexelBufferElements;
  ASSERT_GE(limit, 65536u);
  IcpReduce automatic(ctx()), storage(ctx(), 0.1f, 0.0f, 0.0f, 64, gpu::MapReads::storage);
  const ImageSize fits{limit, 1}, past{limit, 2}, small{320, 240};
  EXPECT_TRUE(automatic.reads_texels(fits, fits));
  EXPECT_TRUE(automatic.reads_texels(small, small));
  EXPECT_FALSE(automatic.reads_texels(past, small));
  EXPECT_FALSE(automatic.reads_texels(small, past));
  EXPECT_FALSE(storage.reads_texels(small, small));
  EXPECT_EQ(automatic.last_kernel(), "");
}

// The two variants read the same words: a real frame preprocessed and reduced through texel
// buffers and through storage buffers gives the same maps at every level and the same 31 sums,
// bit for bit (so switching variants at a device's texel limit changes no result).
TEST_F(GpuTest, TexelAndStorageReadsAgreeBitForBit) {
  SEMAP_NEEDS_DATA("tum-pairs/pair1");
  const auto dir = test::data_dir() / "tum-pairs" / "pair1";
  const auto prev = read_tum_frame(dir, "prev"), curr = read_tum_frame(dir, "curr");
  const ImageSize size{640, 480};
  const glm::vec4 k{525.0f, 525.0f, 319.5f, 239.5f};
  const Eigen::Isometry3d rel = read_tum_pose(dir / "pose_prev.txt").inverse() * read_tum_pose(dir / "pose_curr.txt");
  RenderTarget model(ctx(), size, k);
  const auto mv = vertex_map_cpu(prev.depth, size, k);
  model.vertices.upload(mv);
  model.normals.upload(normal_map_cpu(mv, size));
  model.gradient.upload(intensity_gradient_cpu(intensity_cpu(prev.rgba, size, 1), size));
  struct Run {
    std::vector<glm::vec4> vertices, normals;
    std::vector<float> intensity, sums;
  };
  std::vector<Run> runs;
  for (const gpu::MapReads reads : {gpu::MapReads::automatic, gpu::MapReads::storage}) {
    PreprocessConfig pc;
    pc.reads = reads;
    Preprocess pre(ctx(), size, k, pc);
    pre.upload(curr.depth, curr.rgba);
    IcpReduce reduce(ctx(), 0.1f, 0.0f, 0.0f, 64, reads);
    IcpReduce rolling(ctx(), 0.1f, 0.0f, 0.0f, 64, reads, true);
    gpu::TypedBuffer<float> sums(ctx(), kIcpRowFloats, "sums"), rolling_sums(ctx(), kIcpRowFloats, "rolling sums");
    sums.poison();
    rolling_sums.poison();
    const FrameLevel& fl = pre.level(0);
    const shader::IcpParams p = real_pair_params(rel, k, fl.size, size);
    gpu::CommandStream s(ctx());
    s.begin();
    pre.record(s);
    reduce.record(s, {fl.vertices, fl.normals, fl.intensity, fl.size},
                  {model.vertices, model.normals, model.gradient, model.colors, size}, p, sums);
    rolling.record(s, {fl.vertices, fl.normals, fl.intensity, fl.size},
                   {model.vertices, model.normals, model.gradient, model.colors, size}, p, rolling_sums, 0,
                   {.omega = glm::vec4(0.03f, 0.02f, -0.01f, 0.5f), .velocity = glm::vec4(0.004f, 0.0f, 0.002f, 0.0f)});
    s.submit();
    s.wait();
    Run r;
    for (std::size_t l = 0; l < pre.levels(); ++l) {
      const auto v = pre.level(l).vertices.download(), n = pre.level(l).normals.download();
      const auto i = pre.level(l).intensity.download();
      r.vertices.insert(r.vertices.end(), v.begin(), v.end());
      r.normals.insert(r.normals.end(), n.begin(), n.end());
      r.intensity.insert(r.intensity.end(), i.begin(), i.end());
    }
    r.sums = sums.download();
    const auto rs = rolling_sums.download();
    r.sums.insert(r.sums.end(), rs.begin(), rs.end());
    runs.push_back(std::move(r));
  }
  const auto same_bits = [](const auto& a, const auto& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
  };
  EXPECT_TRUE(same_bits(runs[0].vertices, runs[1].vertices)) << "vertex maps";
  EXPECT_TRUE(same_bits(runs[0].normals, runs[1].normals)) << "normal maps";
  EXPECT_TRUE(same_bits(runs[0].intensity, runs[1].intensity)) << "intensity";
  EXPECT_TRUE(same_bits(runs[0].sums, runs[1].sums)) << "the ICP sums (global and rolling shutter)";
  EXPECT_NE(runs[0].sums[21], runs[0].sums[kIcpRowFloats + 21]) << "the rolling-shutter reduction changed nothing";
  EXPECT_GT(runs[0].sums[28], 1000.0f) << "too few associations to be a meaningful test";
}

}  // namespace
}  // namespace semap::slam
