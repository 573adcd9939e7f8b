// The scheduler: the CNN on its own queue (timeline semaphores between the queues) or on SLAM's
// queue must give the same poses and the same map. That comparison needs a device with two compute
// queues and is skipped elsewhere (lavapipe has one): asking for two queues there takes the
// one-queue path again and would compare the schedule with itself. What any device can check is
// that the one-queue schedule repeats itself: a second run on the same context gives the same map.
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

// Two runs agree in poses, map size, labels and the class map. Tolerance: the same kernels on the
// same data; only the order of floating-point atomics (none in the CNN, some in fusion) may differ.
void expect_same_run(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_LT((a.poses[i].translation() - b.poses[i].translation()).norm(), 1e-4) << "frame " << i;
    EXPECT_LT(Eigen::AngleAxisd((a.poses[i].inverse() * b.poses[i]).linear()).angle(), 1e-4) << "frame " << i;
  }
  EXPECT_NEAR(double(a.surfels), double(b.surfels), 0.001 * a.surfels);
  EXPECT_EQ(a.labels, b.labels);
  ASSERT_EQ(a.classes.size(), b.classes.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.classes.size(); ++i) differ += a.classes[i] != b.classes[i];
  EXPECT_LT(differ, a.classes.size() / 200) << "class maps differ in " << differ << " pixels";
}

TEST_F(GpuTest, OneQueueAndTwoQueuesGiveTheSameMapAndPoses) {
  if (ctx().queues().size() < 2)
    GTEST_SKIP() << "the device has " << ctx().queues().size()
                 << " compute queue: both configurations would take the one-queue path";
  if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
  const RunResult one = run(ctx(), false), two = run(ctx(), true);
  ASSERT_FALSE(one.two_queues);
  ASSERT_TRUE(two.two_queues) << "separate_queues on a two-queue device must use both";
  expect_same_run(one, two);
}

// No state of one run (buffers, counters, label tables, the context's pipelines) leaks into the
// next, and the one-queue schedule has no race that changes the result from run to run.
TEST_F(GpuTest, OneQueueScheduleRepeatsItsMapAndPoses) {
  if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
  const RunResult first = run(ctx(), false), second = run(ctx(), false);
  ASSERT_FALSE(first.two_queues);
  expect_same_run(first, second);
}

}  // namespace
}  // namespace semap::pipeline
