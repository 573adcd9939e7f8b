// pipeline::Runner and the results folder on a few synthetic frames: unreadable and refused
// frames are skipped with warnings, too many in a row and other errors stop the run cleanly,
// the stop flag ends it between frames, a full map is warned about (and stops it when asked),
// write_results writes every file, also after an early stop, and a runner fed frames one by one
// (push mode) keeps the same books as one that pulls them.
#include "cnn/embedded_model.hpp"
#include "io/synth_source.hpp"
#include "pipeline/evaluation.hpp"
#include "pipeline/results.hpp"
#include "pipeline/runner.hpp"
#include "support/gpu_fixture.hpp"
#include "support/ply_reader.hpp"

#include <gmock/gmock.h>

#include <cmath>
#include <set>

namespace semap::pipeline {
namespace {

using ::testing::HasSubstr;

// A synthetic room whose frames fail as told: an IoError, a frame of the wrong size, or another error.
class FaultySource : public io::FrameSource {
public:
  FaultySource(std::size_t frames, std::set<std::size_t> unreadable, std::set<std::size_t> wrong_size = {},
               std::optional<std::size_t> broken = std::nullopt)
      : inner_(options(frames)), unreadable_(std::move(unreadable)), wrong_size_(std::move(wrong_size)), broken_(broken) {}
  std::optional<io::Frame> next() override {
    auto f = inner_.next();
    if (!f) return f;
    if (unreadable_.count(f->index)) throw io::IoError("rgb/" + std::to_string(f->index) + ".png: cannot decode");
    if (broken_ && *broken_ == f->index) throw std::runtime_error("the camera went away");
    if (wrong_size_.count(f->index)) {
      f->rgb = cv::Mat(24, 32, CV_8UC3, cv::Scalar(0, 0, 0));
      f->depth = cv::Mat(24, 32, CV_32FC1, cv::Scalar(1.0f));
    }
    return f;
  }
  const io::Intrinsics& intrinsics() const override { return inner_.intrinsics(); }
  std::optional<std::size_t> size() const override { return inner_.size(); }
  std::string description() const override { return "faulty " + inner_.description(); }
  bool depth_registered() const override { return inner_.depth_registered(); }

private:
  static io::SynthOptions options(std::size_t frames) {
    io::SynthOptions o;
    o.seed = 21;
    o.frames = frames;
    return o;
  }
  io::SyntheticSource inner_;
  std::set<std::size_t> unreadable_, wrong_size_;
  std::optional<std::size_t> broken_;
};

class RunnerTest : public test::GpuTest {
protected:
  void SetUp() override {
    GpuTest::SetUp();
    if (cnn::embedded_model_bytes().empty()) GTEST_SKIP() << "built without engine/cnn/models/lowres_net.onnx";
    dir_ = std::filesystem::temp_directory_path() /
           ("semap_runner_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override {
    std::filesystem::remove_all(dir_);
    GpuTest::TearDown();
  }
  static RunnerConfig config() {
    RunnerConfig c;
    c.pipeline.slam.map.capacity = 300000;
    c.pipeline.semantic.fusion.label_capacity = 2048;
    c.pipeline.slam.warmup_frames = 1;
    return c;
  }
  std::vector<std::string> warnings_;
  void collect(Runner& r) {
    r.on_warning = [this](const std::string& m) { warnings_.push_back(m); };
  }
  bool warned(const std::string& needle) const {
    for (const auto& w : warnings_)
      if (w.find(needle) != std::string::npos) return true;
    return false;
  }
  std::filesystem::path dir_;
};

TEST_F(RunnerTest, SkipsUnreadableAndRefusedFrames) {
  FaultySource source(5, {1}, {3});
  Runner runner(ctx(), source, config());
  collect(runner);
  std::vector<std::size_t> seen;
  runner.on_progress = [&](const Progress& p) { seen.push_back(p.frame); };
  EXPECT_EQ(runner.run(), StopReason::completed);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 2, 4}));
  EXPECT_TRUE(warned("skipping an unreadable frame: rgb/1.png: cannot decode"));
  EXPECT_TRUE(warned("skipping frame 3"));
  const exporter::RunStats s = runner.stats();
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.skipped_frames, 2u);
  EXPECT_EQ(s.warnings_total, 2u);
  EXPECT_EQ(runner.trajectory().size(), 3u);
  ASSERT_TRUE(s.semantic);  // every processed frame has labels and was evaluated
  EXPECT_EQ(s.semantic->frames, 3u);
  EXPECT_TRUE(s.trajectory);
}

TEST_F(RunnerTest, StopsAfterTooManyUnreadableFramesAndWritesTheResults) {
  FaultySource source(6, {1, 2, 3, 4, 5});
  RunnerConfig c = config();
  c.max_bad_frames = 3;
  Runner runner(ctx(), source, c);
  collect(runner);
  EXPECT_EQ(runner.run(), StopReason::unreadable_input);
  EXPECT_TRUE(warned("3 unreadable frames in a row: stopping"));
  const exporter::RunStats s = write_results(dir_, runner);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.stop_reason, "unreadable input");
  for (const auto& f : s.outputs) EXPECT_TRUE(std::filesystem::exists(dir_ / f)) << f;
  EXPECT_EQ(s.outputs.size(), 11u);  // 3 PLY, 6 PNG, trajectory, stats
}

TEST_F(RunnerTest, AnErrorEndsTheRunAndTheResultsAreStillWritten) {
  FaultySource source(5, {}, {}, 2);
  Runner runner(ctx(), source, config());
  collect(runner);
  EXPECT_EQ(runner.run(), StopReason::error);
  EXPECT_TRUE(warned("reading the input failed: the camera went away: stopping"));
  const exporter::RunStats s = write_results(dir_, runner);
  EXPECT_EQ(s.frames, 2u);
  const auto ply = test::read_ply(dir_ / "semantic_map.ply");
  EXPECT_EQ(ply.vertices, s.surfels);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "stats.json"));
}

TEST_F(RunnerTest, TheStopFlagEndsTheRunBetweenFrames) {
  FaultySource source(10, {});
  Runner runner(ctx(), source, config());
  std::atomic<bool> stop{false};
  runner.on_frame = [&](Pipeline&, const io::Frame&, const FrameReport&) {
    if (runner.trajectory().size() == 2) stop = true;
  };
  EXPECT_EQ(runner.run(&stop), StopReason::interrupted);
  EXPECT_EQ(runner.stats().frames, 2u);
  EXPECT_EQ(runner.stats().stop_reason, "interrupted");
}

TEST_F(RunnerTest, AFullMapIsWarnedAboutAndStopsTheRunWhenAsked) {
  FaultySource source(3, {});
  RunnerConfig c = config();
  c.pipeline.slam.map.capacity = 5000;
  c.pipeline.semantic.fusion.label_capacity = 16;
  c.stop_when_full = true;
  Runner runner(ctx(), source, c);
  collect(runner);
  EXPECT_EQ(runner.run(), StopReason::map_full);
  EXPECT_TRUE(warned("the surfel map is full (capacity 5000)"));
  EXPECT_TRUE(warned("the map is full: stopping"));
  const exporter::RunStats s = runner.stats();
  EXPECT_EQ(s.frames, 1u);
  EXPECT_GT(s.surfels_refused, 0u);
  EXPECT_LE(s.surfels, 5000u);
}

TEST_F(RunnerTest, AFailingFrameCallbackIsAWarning) {
  FaultySource source(2, {});
  Runner runner(ctx(), source, config());
  collect(runner);
  runner.on_frame = [](Pipeline&, const io::Frame&, const FrameReport&) { throw std::runtime_error("disk full"); };
  EXPECT_EQ(runner.run(), StopReason::completed);
  EXPECT_EQ(runner.stats().frames, 2u);
  EXPECT_TRUE(warned("after frame 0 (synth-21/000000): disk full"));
}

TEST_F(RunnerTest, PushModeKeepsTheSameBooksAsARunAndRaisesErrors) {
  // The frames of a 3-frame room, pulled by run() and fed one by one with a refused frame among them.
  FaultySource pulled(3, {});
  Runner run(ctx(), pulled, config());
  EXPECT_EQ(run.run(), StopReason::completed);

  FaultySource source(3, {});
  Runner fed(ctx(), source.intrinsics(), "fed frames", config());
  collect(fed);
  EXPECT_THROW(fed.run(), std::logic_error);  // no source to pull from
  while (auto f = source.next()) {
    if (f->index == 1) {
      io::Frame wrong = *f;
      wrong.rgb = cv::Mat(24, 32, CV_8UC3, cv::Scalar(0, 0, 0));
      EXPECT_THROW(fed.feed(wrong), FrameRejected);  // reaches the caller instead of a warning
    }
    EXPECT_EQ(fed.feed(*f).frame, f->index);
  }
  EXPECT_TRUE(warnings_.empty());
  EXPECT_THROW(fed.start(Eigen::Isometry3d::Identity()), std::logic_error);  // built by the first frame
  const exporter::RunStats a = run.stats(), b = fed.stats();
  EXPECT_EQ(b.source, "fed frames");
  EXPECT_EQ(b.frames, 3u);
  EXPECT_EQ(b.skipped_frames, 1u);
  EXPECT_EQ(b.surfels, a.surfels);
  EXPECT_EQ(b.labels, a.labels);
  ASSERT_TRUE(a.semantic && b.semantic);
  EXPECT_EQ(b.semantic->pixel_acc, a.semantic->pixel_acc);
  ASSERT_EQ(fed.trajectory().size(), run.trajectory().size());
  for (std::size_t i = 0; i < run.trajectory().size(); ++i)
    EXPECT_TRUE(fed.trajectory()[i].pose.isApprox(run.trajectory()[i].pose, 1e-9)) << i;
  // Per-frame stage times of the last frame, warm-up or not.
  const auto last = fed.pipeline()->last_stage_ms();
  EXPECT_TRUE(last.count("cnn") && last.count("preprocess"));
}

TEST(SemanticEvaluationFrames, EveryKthLabelledFrameBeforeTheLimit) {
  io::Frame f;
  f.labels = cv::Mat(2, 2, CV_8UC1, cv::Scalar(1));
  const auto wanted = [&](const SemanticEvaluation& e) {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < 40; ++i) {
      f.index = i;
      if (e.wants(f)) v.push_back(i);
    }
    return v;
  };
  EXPECT_EQ(wanted(SemanticEvaluation(10)), (std::vector<std::size_t>{9, 19, 29, 39}));
  EXPECT_EQ(wanted(SemanticEvaluation(10, class_count, 30)), (std::vector<std::size_t>{9, 19, 29}));
  EXPECT_EQ(wanted(SemanticEvaluation(10, class_count, 29)), (std::vector<std::size_t>{9, 19}));
  EXPECT_TRUE(wanted(SemanticEvaluation(0)).empty());
  f.labels = cv::Mat();  // a frame without ground truth is never scored
  EXPECT_TRUE(wanted(SemanticEvaluation(1)).empty());
}

TEST(SemanticTable, ListsTheClassesPresentAndTheAverages) {
  semantic::SemanticSummary s;
  s.per_class_acc.assign(14, NAN);
  s.per_class_iou.assign(14, NAN);
  s.per_class_acc[5] = 0.9, s.per_class_iou[5] = 0.8;
  s.class_acc = 0.9, s.pixel_acc = 0.85, s.miou = 0.8, s.coverage = 0.95, s.frames = 3, s.pixels = 1000;
  const std::string t = semantic_table(s);
  EXPECT_THAT(t, HasSubstr("floor"));
  EXPECT_THAT(t, HasSubstr("90.0"));
  EXPECT_THAT(t, ::testing::Not(HasSubstr("wall")));
  for (const char* row : {"class average", "pixel average", "mean IoU", "coverage", "95.0", "3 frames"})
    EXPECT_THAT(t, HasSubstr(row));
}

}  // namespace
}  // namespace semap::pipeline
