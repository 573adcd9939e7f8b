// The whole per-frame flow with the shipped model on a few synthetic frames: it runs every
// stage, keeps the map labelled, and rejects frames of the wrong size without touching the map.
#include "base/classes.hpp"
#include "cnn/embedded_model.hpp"
#include "small_pipeline.hpp"
#include "pipeline/pipeline.hpp"
#include "semantic/segment_wise_fusion.hpp"
#include "semantic/semantic_metrics.hpp"
#include "support/gpu_fixture.hpp"

namespace semap::pipeline {
namespace {

using test::GpuTest;

TEST_F(GpuTest, EveryStageRunsOnEveryFrame) {
  if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
  const io::SynthOptions so = test::small_room(11, 6);
  io::SyntheticSource source(so);
  Pipeline pipeline(ctx(), source.intrinsics(), test::small_pipeline_config(), source.pose_at(0));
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

// A network output given from an earlier pass replaces the network: the semantic stage reads it
// (here a made-up one, floor everywhere), the network does not run, and a given output of the
// wrong size is refused with the frame's name before anything is recorded.
TEST_F(GpuTest, AGivenNetworkOutputReplacesTheNetwork) {
  if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
  io::SyntheticSource source(test::small_room(11, 2));
  Pipeline pipeline(ctx(), source.intrinsics(), test::small_pipeline_config(), source.pose_at(0));
  pipeline.process(*source.next());
  const NetworkOutput first = pipeline.network_output();
  ASSERT_FALSE(first.prob.empty());
  EXPECT_EQ(first.prob.size(), first.labels.size() * std::size_t(class_count));
  const std::uint32_t floor = 5;
  ASSERT_EQ(class_names[floor], std::string_view("floor"));
  NetworkOutput floor_everywhere{std::vector<float>(first.prob.size(), 0.0f),
                                 std::vector<std::uint32_t>(first.labels.size(), floor)};
  const std::size_t cells = first.labels.size();
  for (std::size_t i = 0; i < cells; ++i) floor_everywhere.prob[floor * cells + i] = 1.0f;

  io::Frame bad_output_frame = *source.next();
  NetworkOutput short_output = floor_everywhere;
  short_output.labels.pop_back();
  const auto surfels = pipeline.slam().map().counts().surfels;
  try {
    pipeline.process(bad_output_frame, std::nullopt, &short_output);
    FAIL() << "a network output one cell short was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'" + bad_output_frame.name + "'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("network output"), std::string::npos) << e.what();
  }
  EXPECT_EQ(pipeline.slam().map().counts().surfels, surfels);

  pipeline.process(bad_output_frame, std::nullopt, &floor_everywhere);
  const auto classes = pipeline.semantic().network_classes();
  EXPECT_EQ(std::count(classes.begin(), classes.end(), std::uint8_t(floor)), std::ptrdiff_t(classes.size()));
  const NetworkOutput read_back = pipeline.network_output();
  EXPECT_EQ(read_back.prob, floor_everywhere.prob);
  EXPECT_EQ(read_back.labels, floor_everywhere.labels);
}

// SLAM's label view (drawn with the model maps in one pass) serves the segment-wise fusion: the
// run gives the same poses, surfels, label maps and class maps as a run whose fusion draws the
// map itself, and it used the offered view on every frame (and for label_map / class_map at the
// frame's pose). The two runs can differ only where the device's threads hand out surfel slots
// in another order (appends and compaction are atomic): a tie of equal depths then goes to
// another surfel. That is rare, so nearly every pixel must agree.
TEST_F(GpuTest, SharedLabelViewGivesTheSameMapsAsDrawingItAgain) {
  if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
  const io::SynthOptions so = test::small_room(13, 4);
  struct Result {
    std::vector<Eigen::Isometry3d> poses;
    std::vector<std::vector<std::uint32_t>> labels;
    std::vector<std::vector<std::uint8_t>> classes;
    std::uint32_t surfels = 0, map_labels = 0;
    std::uint64_t offered = 0, drawn = 0;
  };
  auto run = [&](bool share) {
    io::SyntheticSource source(so);
    PipelineConfig config = test::small_pipeline_config();
    config.share_label_view = share;
    Pipeline pipeline(ctx(), source.intrinsics(), config, source.pose_at(0));
    EXPECT_EQ(pipeline.slam().config().label_view_footprint_px >= 0.0f, share);
    Result r;
    while (auto frame = source.next()) {
      const auto report = pipeline.process(*frame);
      r.poses.push_back(report.pose);
      r.labels.push_back(pipeline.label_map(report.pose));
      r.classes.push_back(pipeline.class_map(report.pose));
    }
    r.surfels = pipeline.slam().map().counts().surfels;
    r.map_labels = pipeline.semantic().counts().labels;
    const auto& fusion = dynamic_cast<const semantic::SegmentWiseFusion&>(pipeline.semantic().fusion());
    r.offered = fusion.view().offered_used();
    r.drawn = fusion.view().drawn();
    return r;
  };
  const Result shared = run(true), own = run(false);
  ASSERT_EQ(shared.poses.size(), so.frames);
  ASSERT_EQ(own.poses.size(), so.frames);
  std::size_t pixels = 0, labels_differ = 0, classes_differ = 0;
  for (std::size_t t = 0; t < so.frames; ++t) {
    SCOPED_TRACE("frame " + std::to_string(t));
    EXPECT_LT((shared.poses[t].matrix() - own.poses[t].matrix()).norm(), 1e-6) << "poses differ";
    ASSERT_EQ(shared.labels[t].size(), own.labels[t].size());
    for (std::size_t i = 0; i < shared.labels[t].size(); ++i) {
      labels_differ += shared.labels[t][i] != own.labels[t][i];
      classes_differ += shared.classes[t][i] != own.classes[t][i];
    }
    pixels += shared.labels[t].size();
  }
  std::cerr << "[shared label view] " << labels_differ << " labels and " << classes_differ << " classes differ of "
            << pixels << " pixels; surfels " << shared.surfels << " / " << own.surfels << "\n";
  EXPECT_LE(labels_differ, pixels / 1000);
  EXPECT_LE(classes_differ, pixels / 1000);
  EXPECT_NEAR(double(shared.surfels), double(own.surfels), 0.001 * own.surfels);
  EXPECT_EQ(shared.map_labels, own.map_labels);
  // Every frame was fused; with the view shared, label_map() and class_map() at the frame's pose
  // read it too, and without, they read the fusion's own drawing of that frame.
  EXPECT_EQ(shared.offered, 3 * so.frames);
  EXPECT_EQ(shared.drawn, 0u);
  EXPECT_EQ(own.offered, 0u);
  EXPECT_EQ(own.drawn, so.frames);
}

}  // namespace
}  // namespace semap::pipeline
