// The scheduler: the CNN on its own queue (timeline semaphores between the queues) or on SLAM's
// queue must give the same poses and the same map. On a device with one compute queue (lavapipe)
// both configurations take the one-queue path and the test checks that the pipeline is
// deterministic; on a device with two it compares the two schedules.
#include "cnn/embedded_model.hpp"
#include "io/synth_source.hpp"
#include "pipeline/pipeline.hpp"
#include "support/gpu_fixture.hpp"

namespace semap::pipeline {
namespace {

using test::GpuTest;

struct RunResult {
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::uint8_t> classes;  // class map at the last pose
  std::uint32_t surfels = 0, labels = 0;
  bool two_queues = false;
};

RunResult run(gpu::Context& ctx, bool separate_queues) {
  io::SynthOptions so;
  so.seed = 21;
  so.frames = 5;
  io::SyntheticSource source(so);
  PipelineConfig config;
  config.separate_queues = separate_queues;
  config.slam.map.capacity = 300000;
  config.semantic.fusion.label_capacity = 2048;
  Pipeline pipeline(ctx, source.intrinsics(), config, source.pose_at(0));
  RunResult r;
  r.two_queues = pipeline.two_queues();
  while (auto frame = source.next()) r.poses.push_back(pipeline.process(*frame).pose);
  r.classes = pipeline.class_map(r.poses.back());
  r.surfels = pipeline.slam().map().counts().surfels;
  r.labels = pipeline.semantic().counts().labels;
  return r;
}

TEST_F(GpuTest, OneQueueAndTwoQueuesGiveTheSameMapAndPoses) {
  if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
  const RunResult one = run(ctx(), false), two = run(ctx(), true);
  EXPECT_FALSE(one.two_queues);
  EXPECT_EQ(two.two_queues, ctx().queues().size() > 1);
  ASSERT_EQ(one.poses.size(), two.poses.size());
  // Tolerance: the same kernels on the same data; only the order of floating-point atomics
  // (none in the CNN, some in fusion) may differ between schedules.
  for (std::size_t i = 0; i < one.poses.size(); ++i) {
    EXPECT_LT((one.poses[i].translation() - two.poses[i].translation()).norm(), 1e-4) << "frame " << i;
    EXPECT_LT(Eigen::AngleAxisd((one.poses[i].inverse() * two.poses[i]).linear()).angle(), 1e-4) << "frame " << i;
  }
  EXPECT_NEAR(double(one.surfels), double(two.surfels), 0.001 * one.surfels);
  EXPECT_EQ(one.labels, two.labels);
  ASSERT_EQ(one.classes.size(), two.classes.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < one.classes.size(); ++i) differ += one.classes[i] != two.classes[i];
  EXPECT_LT(differ, one.classes.size() / 200) << "class maps differ in " << differ << " pixels";
}

}  // namespace
}  // namespace semap::pipeline
