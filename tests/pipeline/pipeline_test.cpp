// The whole per-frame flow with the shipped model on a few synthetic frames: it runs every
// stage, keeps the map labelled, and rejects frames of the wrong size without touching the map.
#include "cnn/embedded_model.hpp"
#include "io/synth_source.hpp"
#include "pipeline/pipeline.hpp"
#include "semantic/semantic_metrics.hpp"
#include "support/gpu_fixture.hpp"

namespace semap::pipeline {
namespace {

using test::GpuTest;

TEST_F(GpuTest, EveryStageRunsOnEveryFrame) {
  if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
  io::SynthOptions so;
  so.seed = 11;
  so.frames = 6;
  io::SyntheticSource source(so);
  PipelineConfig config;
  config.slam.map.capacity = 300000;
  config.semantic.fusion.label_capacity = 2048;
  Pipeline pipeline(ctx(), source.intrinsics(), config, source.pose_at(0));
  EXPECT_EQ(pipeline.two_queues(), ctx().queues().size() > 1);
  semantic::SemanticMetrics metrics;
  std::size_t n = 0;
  while (auto frame = source.next()) {
    const auto report = pipeline.process(*frame);
    EXPECT_TRUE(report.tracked) << "frame " << frame->index;
    ++n;
    if (!frame->labels.empty() && n == so.frames) {
      const auto classes = pipeline.class_map(report.pose);
      metrics.add(std::span<const std::uint8_t>(classes), {frame->labels.data, frame->labels.total()});
    }
  }
  const auto summary = metrics.summary();
  EXPECT_GT(summary.coverage, 0.5);     // most of the view carries a class
  EXPECT_GT(summary.pixel_acc, 0.3);    // a trained network on a room it never saw, six frames in
  EXPECT_GT(pipeline.semantic().counts().labels, 3u);
  const auto stages = pipeline.stage_medians();
  for (const char* stage : {"cnn", "geometric edge map", "segmentation improvement", "map update",
                            "rendered label map", "probability fusion"})
    EXPECT_TRUE(stages.count(stage)) << "no timing for stage " << stage;

  // A frame of the wrong size is refused with its name and changes nothing.
  const auto surfels = pipeline.slam().map().counts().surfels;
  io::Frame bad;
  bad.name = "tiny.png";
  bad.rgb = cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  bad.depth = cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f));
  try {
    pipeline.process(bad);
    FAIL() << "a 10x10 frame was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tiny.png"), std::string::npos);
  }
  EXPECT_EQ(pipeline.slam().map().counts().surfels, surfels);
}

}  // namespace
}  // namespace semap::pipeline
