// The semantic half of the per-frame flow on a synthetic room, with a stand-in for the CNN made
// from the ground truth (the block-majority class of each 8×8 cell, as the network is trained to
// output), so the test checks segmentation, propagation, the map update and the fusion, not the
// network: the map's class at the current pose must agree with the ground truth. The map is
// fused at the ground-truth poses (tracking is tested on its own in tests/slam).
#include "base/classes.hpp"
#include "io/synth_source.hpp"
#include "pipeline/semantic_stage.hpp"
#include "semantic/semantic_metrics.hpp"
#include "slam/tracker.hpp"
#include "support/gpu_fixture.hpp"

#include <array>

namespace semap::pipeline {
namespace {

using test::GpuTest;

constexpr ImageSize kSize{320, 240};
constexpr std::uint32_t kClasses = class_count;

// S̃ and its argmax from ground-truth labels: 0.86 on each cell's majority class.
struct OracleCnn {
  gpu::TypedBuffer<float> prob;
  gpu::TypedBuffer<std::uint32_t> classes;
  explicit OracleCnn(gpu::Context& ctx) : prob(ctx, 40 * 30 * kClasses, "oracle S~"), classes(ctx, 40 * 30, "oracle classes") {}
  void set(const cv::Mat& labels) {
    std::vector<float> p(40 * 30 * kClasses, 0.01f);
    std::vector<std::uint32_t> c(40 * 30);
    for (int t = 0; t < 30; ++t)
      for (int s = 0; s < 40; ++s) {
        std::array<int, kClasses> votes{};
        for (int y = 8 * t; y < 8 * t + 8; ++y)
          for (int x = 8 * s; x < 8 * s + 8; ++x) ++votes[labels.at<std::uint8_t>(y, x)];
        votes[0] = 0;
        const int best = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
        const std::size_t v = std::size_t(t) * 40 + s;
        c[v] = static_cast<std::uint32_t>(best);
        p[best * 1200 + v] = 0.87f;
      }
    prob.upload(p);
    classes.upload(c);
  }
};

struct Run {
  double pixel_acc = 0;
  std::uint32_t labels = 0, surfels = 0;
  std::size_t segment_bytes = 0, surfel_bytes = 0;
  semantic::FusionCounts counts;
};

Run run_mode(gpu::Context& ctx, semantic::FusionMode mode, std::size_t frames) {
  io::SynthOptions so;
  so.seed = 5;
  so.frames = frames;
  so.width = kSize.width;
  so.height = kSize.height;
  // Exact depth: the test is about labels, and the Kinect model's per-pixel independent noise
  // (stronger on normals than a real sensor's correlated noise at 320x240) buries the
  // geometric edges; the sensor model is exercised by the SLAM and io tests.
  so.render.sensor_noise = false;
  io::SyntheticSource source(so);
  const auto& k = source.intrinsics();
  const glm::vec4 intrinsics{k.fx, k.fy, k.cx, k.cy};
  slam::SurfelMapConfig map_config;
  map_config.capacity = 400000;
  slam::SurfelMap map(ctx, kSize, intrinsics, map_config);
  slam::Preprocess frame_maps(ctx, kSize, intrinsics);
  SemanticConfig config;
  config.fusion.mode = mode;
  config.fusion.label_capacity = 4096;
  SemanticStage mapping(ctx, kSize, intrinsics, kClasses, map_config.capacity, config);
  OracleCnn cnn(ctx);
  semantic::SemanticMetrics metrics(kClasses);
  gpu::CommandStream s(ctx);
  Run run;
  while (auto frame = source.next()) {
    const std::vector<float> depth(frame->depth.begin<float>(), frame->depth.end<float>());
    const auto rgba = slam::pack_rgba({frame->rgb.data, frame->rgb.total() * 3});
    const glm::mat4 c2w = slam::to_glm(*frame->gt_pose);
    frame_maps.upload(depth, rgba);
    s.begin();
    frame_maps.record(s);
    map.record_fuse(s, frame_maps.level(0).vertices, frame_maps.level(0).normals, frame_maps.color(), c2w,
                    static_cast<std::uint32_t>(frame->index));
    map.record_cleanup(s, static_cast<std::uint32_t>(frame->index));
    s.submit();
    s.wait();
    map.sync();
    cnn.set(frame->labels);
    const glm::mat4 w2c = glm::inverse(c2w);
    mapping.process(frame_maps.level(0), cnn::whole(cnn.prob.raw()), cnn.classes, map, w2c, true);
    if (frame->index + 1 == frames) {
      const auto predicted = mapping.class_map(map, w2c);
      metrics.add(std::span<const std::uint8_t>(predicted), {frame->labels.data, frame->labels.total()});
    }
  }
  run.pixel_acc = metrics.summary().pixel_acc;
  run.counts = mapping.counts();
  run.surfels = map.counts().surfels;
  run.labels = mapping.counts().labels;
  run.segment_bytes = mapping.fusion().segment_prob_bytes();
  run.surfel_bytes = semantic::per_surfel_prob_bytes(run.surfels, kClasses);
  return run;
}

TEST_F(GpuTest, SegmentModeLabelsTheMapLikeTheGroundTruth) {
  const auto run = run_mode(ctx(), semantic::FusionMode::segment, 12);
  EXPECT_GT(run.pixel_acc, 0.75) << "labels " << run.labels << ", surfels " << run.surfels;
  EXPECT_GT(run.labels, 5u);
  EXPECT_LT(run.labels, 2000u);
  EXPECT_EQ(run.counts.labels_refused, 0u);
  EXPECT_LT(run.segment_bytes * 100, run.surfel_bytes);  // the paper's memory argument
}

TEST_F(GpuTest, OtherModesRunOnTheSameMap) {
  for (const auto mode : {semantic::FusionMode::geometric, semantic::FusionMode::surfel, semantic::FusionMode::frame}) {
    const auto run = run_mode(ctx(), mode, 6);
    EXPECT_GT(run.pixel_acc, 0.6) << semantic::mode_name(mode);
  }
  EXPECT_THROW(semantic::parse_mode("voxel"), std::invalid_argument);
  EXPECT_EQ(semantic::parse_mode("surfel"), semantic::FusionMode::surfel);
}

}  // namespace
}  // namespace semap::pipeline
