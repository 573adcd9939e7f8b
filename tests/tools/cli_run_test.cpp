// `semap run`, `semap eval` and `semap bench` as a user runs them: the program is started in
// its own process with --validation (any validation message is a warning and exit status 1,
// and the tests also look for them in stderr), on a few frames so that the suite stays fast.
#include "cli_process.hpp"
#include "base/classes.hpp"
#include "io/synth_source.hpp"
#include "support/ply_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <iterator>
#include <fstream>
#include <sstream>
#include <vector>

namespace semap::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

class CliRunTest : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("semap_cli_" + std::to_string(getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  const fs::path& dir() const { return dir_; }

  // A synthetic TUM-layout sequence with labels and ground truth.
  fs::path write_sequence(const std::string& name, std::size_t frames) {
    io::SynthOptions o;
    o.seed = 5;
    o.frames = frames;
    io::write_sequence(dir_ / name, o);
    return dir_ / name;
  }

  static nlohmann::json read_json(const fs::path& file) { return nlohmann::json::parse(read_file(file)); }

private:
  fs::path dir_;
};

void expect_clean(const CliResult& r) {
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, Not(HasSubstr("validation:")));
}

// The labelled PLY: the documented properties, a body of exactly count records, colours in the palette.
void expect_labelled_ply(const fs::path& file, bool coloured_by_class) {
  SCOPED_TRACE(file.string());
  const PlyFile ply = read_ply(file);
  EXPECT_EQ(ply.format, "binary_little_endian");
  EXPECT_GT(ply.vertices, 1000u);
  std::vector<std::string> names;
  for (const auto& p : ply.properties) names.push_back(p.second);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "z", "nx", "ny", "nz", "red", "green", "blue", "label", "class",
                                             "class_confidence", "radius", "confidence"}));
  EXPECT_EQ(ply.file_bytes, ply.header_bytes + ply.vertices * ply.record_bytes);
  std::size_t labelled = 0, classified = 0;
  for (const auto& row : ply.rows) {
    const int c = int(row.at("class"));
    ASSERT_GE(c, 0);
    ASSERT_LT(c, class_count);
    labelled += row.at("label") >= 0;
    classified += c > 0;
    EXPECT_GE(row.at("class_confidence"), 0.0);
    EXPECT_LE(row.at("class_confidence"), 1.0 + 1e-5);
    if (coloured_by_class) {
      const auto& colour = class_colours[std::size_t(c)];
      EXPECT_EQ(row.at("red"), colour.r);
      EXPECT_EQ(row.at("green"), colour.g);
      EXPECT_EQ(row.at("blue"), colour.b);
    }
  }
  EXPECT_GT(labelled, ply.rows.size() / 2);
  EXPECT_GT(classified, ply.rows.size() / 2);
}

TEST_F(CliRunTest, RunWritesEveryOutput) {
  const fs::path out = dir() / "results";
  const auto r = run_semap({"run", "--frames", "4", "--warmup", "1", "--save-every", "2", "--progress-every", "1",
                            "--out", out.string(), "--validation"},
                           dir());
  expect_clean(r);
  EXPECT_THAT(r.err, HasSubstr("frame 3"));  // the progress line
  for (const char* f : {"semantic_map.ply", "segment_map.ply", "map.ply", "trajectory.txt", "stats.json",
                        "semantic_final.png", "segments_final.png", "colour_final.png", "semantic_overview.png",
                        "segments_overview.png", "colour_overview.png", "views/semantic_000001.png",
                        "views/segments_000003.png", "views/colour_000003.png", "frame_final.png",
                        "views/frame_000001.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    if (fs::exists(out / f)) {
      EXPECT_GT(fs::file_size(out / f), 0u) << f;
    }
  }
  expect_labelled_ply(out / "semantic_map.ply", true);
  expect_labelled_ply(out / "segment_map.ply", false);
  // The final and overview pictures at three times the camera's 320×240; the class ones with a
  // legend under them; views/ at the camera's size.
  for (const char* f : {"colour_overview.png", "segments_final.png"}) {
    const cv::Mat picture = cv::imread((out / f).string());
    EXPECT_EQ(picture.cols, 960) << f;
    EXPECT_EQ(picture.rows, 720) << f;
  }
  const cv::Mat with_legend = cv::imread((out / "semantic_overview.png").string());
  EXPECT_EQ(with_legend.cols, 960);
  EXPECT_GT(with_legend.rows, 720);
  EXPECT_EQ(cv::imread((out / "views/colour_000001.png").string()).cols, 320);

  // trajectory.txt: one TUM line per frame.
  std::ifstream trajectory(out / "trajectory.txt");
  std::size_t lines = 0;
  for (std::string line; std::getline(trajectory, line);)
    if (!line.empty() && line[0] != '#') {
      std::istringstream words(line);
      double v[8];
      for (double& x : v) EXPECT_TRUE(bool(words >> x)) << line;
      ++lines;
    }
  EXPECT_EQ(lines, 4u);

  // stats.json: the DESIGN.md keys.
  const auto j = read_json(out / "stats.json");
  EXPECT_EQ(j.at("frames"), 4);
  EXPECT_GT(j.at("fps").get<double>(), 0.0);
  for (const char* stage : {"cnn", "geometric edge map", "segmentation improvement", "map update",
                            "rendered label map", "probability fusion", "tracking", "fusion"}) {
    ASSERT_TRUE(j.at("stages_ms").contains(stage)) << stage;
    EXPECT_GT(j["stages_ms"][stage].get<double>(), 0.0) << stage;
  }
  EXPECT_TRUE(j.at("tracking_failures").is_number_integer());
  EXPECT_GT(j.at("surfels").get<int>(), 1000);
  EXPECT_GT(j.at("labels").get<int>(), 3);
  for (const char* k : {"ate_rmse_m", "rpe_trans_m", "rpe_rot_deg"}) EXPECT_TRUE(j.at(k).is_number()) << k;
  const auto& semantic = j.at("semantic");
  for (const char* k : {"pixel_acc", "class_acc", "miou", "coverage"}) {
    EXPECT_GE(semantic.at(k).get<double>(), 0.0) << k;
    EXPECT_LE(semantic.at(k).get<double>(), 1.0) << k;
  }
  EXPECT_FALSE(semantic.at("per_class").empty());
  EXPECT_GT(j.at("memory").at("prob_bytes_segment").get<double>(), 0.0);
  EXPECT_GT(j["memory"].at("prob_bytes_surfel").get<double>(), j["memory"]["prob_bytes_segment"].get<double>());
  EXPECT_GT(j["memory"].at("device_bytes").get<double>(), 0.0);
  EXPECT_THAT(j.at("device").get<std::string>(), Not(::testing::IsEmpty()));
  EXPECT_EQ(j.at("mode"), "segment");
  EXPECT_EQ(j.at("stop_reason"), "completed");
}

TEST_F(CliRunTest, UnreadableFramesAreSkippedWithAWarning) {
  const fs::path seq = write_sequence("seq", 5);
  std::ofstream(seq / "rgb" / "000001.png", std::ios::binary | std::ios::trunc) << "not a png";
  fs::remove(seq / "depth" / "000003.png");
  const fs::path out = dir() / "results";
  const fs::path log = dir() / "frames.csv";
  const auto r = run_semap({"run", seq.string(), "--out", out.string(), "--warmup", "1", "--frame-log", log.string(),
                            "--validation"},
                           dir());
  expect_clean(r);
  EXPECT_THAT(r.err, HasSubstr("warning: skipping an unreadable frame: " + (seq / "rgb" / "000001.png").string()));
  EXPECT_THAT(r.err, HasSubstr((seq / "depth" / "000003.png").string()));
  const auto j = read_json(out / "stats.json");
  EXPECT_EQ(j.at("frames"), 3);
  EXPECT_EQ(j.at("skipped_frames"), 2);
  EXPECT_EQ(j.at("stop_reason"), "completed");
  EXPECT_EQ(j.at("warnings").size(), 2u);
  for (const char* f : {"semantic_map.ply", "segment_map.ply", "trajectory.txt", "semantic_final.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  // The frame log: a row for each processed frame only, its last row the final map's figures.
  std::ifstream csv(log);
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "frame,tracked,surfels,labels,device_bytes,host_rss_bytes,wall_ms");
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    ASSERT_EQ(row.size(), 7u) << line;
    rows.push_back(row);
  }
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(rows[i][0], double(2 * i)) << "frames 1 and 3 were skipped";
    EXPECT_GT(rows[i][2], 1000) << "surfels";
    EXPECT_GT(rows[i][5], 1e6) << "resident host bytes";
    EXPECT_GT(rows[i][6], 0) << "wall ms";
  }
  EXPECT_EQ(rows.back()[2], j.at("surfels").get<double>());
  EXPECT_EQ(rows.back()[3], j.at("labels").get<double>());
  EXPECT_EQ(rows.back()[4], j.at("memory").at("device_bytes").get<double>());
}

TEST_F(CliRunTest, TooManyUnreadableFramesStopCleanly) {
  const fs::path seq = write_sequence("seq", 4);
  for (const char* f : {"000001.png", "000002.png", "000003.png"}) fs::remove(seq / "depth" / f);
  const fs::path out = dir() / "results";
  const auto r = run_semap({"run", seq.string(), "--out", out.string(), "--max-bad-frames", "2", "--validation"}, dir());
  EXPECT_EQ(r.status, 1) << r.err;  // stopped on an error, results still written
  EXPECT_THAT(r.err, HasSubstr("2 unreadable frames in a row: stopping"));
  EXPECT_THAT(r.err, Not(HasSubstr("validation:")));
  const auto j = read_json(out / "stats.json");
  EXPECT_EQ(j.at("frames"), 1);
  EXPECT_EQ(j.at("stop_reason"), "unreadable input");
  EXPECT_TRUE(fs::exists(out / "semantic_map.ply"));
}

TEST_F(CliRunTest, ConfigFileSetsOptionsAndTheCommandLineWins) {
  const fs::path config = dir() / "run.json";
  std::ofstream(config) << R"({"frames": 2, "mode": "geometric", "warmup": 0, "save_every": 0, "quiet": true})";
  const fs::path out = dir() / "results";
  const auto r = run_semap({"run", "--config", config.string(), "--frames", "3", "--out", out.string(), "--validation"}, dir());
  expect_clean(r);
  const auto j = read_json(out / "stats.json");
  EXPECT_EQ(j.at("frames"), 3);  // the command line over the file
  EXPECT_EQ(j.at("mode"), "geometric");
}

TEST_F(CliRunTest, ConfigFileErrorsNameTheKeyAndTheFile) {
  const fs::path config = dir() / "run.conf";
  std::ofstream(config) << "# a key = value config\nframes = 2\ncolour = red\n";
  auto r = run_semap({"run", "--config", config.string()}, dir());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown key 'colour' in config " + config.string() + ":3"));

  std::ofstream(config, std::ios::trunc) << "frames = many\n";
  r = run_semap({"run", "--config", config.string()}, dir());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("'frames' in " + config.string() + ":1 expects an integer, got 'many'"));

  std::ofstream(config, std::ios::trunc) << "{\"mode\": [1]}";
  r = run_semap({"run", "--config", config.string()}, dir());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("key 'mode' must be a string, number or boolean"));
}

TEST_F(CliRunTest, SigintStopsAfterTheFrameAndWritesTheResults) {
  const fs::path out = dir() / "results";
  CliProcess p({"run", "--out", out.string(), "--progress-every", "1", "--warmup", "1", "--validation"}, dir());
  ASSERT_TRUE(p.wait_for_stderr("frame 1 ", std::chrono::seconds(120))) << p.err();
  p.signal(SIGINT);
  EXPECT_EQ(p.wait(), 130) << p.err();
  EXPECT_THAT(p.err(), HasSubstr("interrupted (signal 2)"));
  EXPECT_THAT(p.err(), Not(HasSubstr("validation:")));
  const auto j = read_json(out / "stats.json");
  EXPECT_EQ(j.at("stop_reason"), "interrupted");
  EXPECT_GE(j.at("frames").get<int>(), 2);
  EXPECT_LT(j.at("frames").get<int>(), 300);
  for (const char* f : {"semantic_map.ply", "segment_map.ply", "trajectory.txt", "semantic_overview.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

TEST_F(CliRunTest, SegmentWritesTheSemanticKeysToStatsJson) {
  const fs::path seq = write_sequence("seq", 2);
  const fs::path out = dir() / "segmented";
  const auto r = run_semap({"segment", seq.string(), "--out", out.string()}, dir());
  expect_clean(r);
  const auto j = read_json(out / "stats.json");
  EXPECT_EQ(j.at("frames"), 2);
  EXPECT_EQ(j.at("mode"), "frame");
  EXPECT_GT(j.at("stages_ms").at("cnn").get<double>(), 0.0);
  for (const char* key : {"semantic", "semantic_cells"}) {
    const auto& sem = j.at(key);
    EXPECT_EQ(sem.at("frames"), 2) << key;
    for (const char* k : {"pixel_acc", "class_acc", "miou", "coverage"}) {
      const double v = sem.at(k).get<double>();
      EXPECT_TRUE(v >= 0.0 && v <= 1.0) << key << "." << k << " = " << v;
    }
    EXPECT_FALSE(sem.at("per_class").empty()) << key;
  }
  // The same figure as metrics.txt's 320x240 line (4 decimals there).
  std::ifstream text(out / "metrics.txt");
  const std::string metrics((std::istreambuf_iterator<char>(text)), std::istreambuf_iterator<char>());
  char expected[32];
  std::snprintf(expected, sizeof expected, "pixel accuracy %.4f", j["semantic"]["pixel_acc"].get<double>());
  EXPECT_THAT(metrics, HasSubstr(std::string("320x240 pixels (cells upsampled x8): ") + expected));
}

TEST_F(CliRunTest, EvalPrintsTheTableAndWritesTheKeys) {
  const fs::path seq = write_sequence("seq", 3);
  const fs::path json = dir() / "eval.json";
  const auto r = run_semap({"eval", seq.string(), "--json", json.string(), "--warmup", "1", "--validation"}, dir());
  expect_clean(r);
  for (const char* row : {"class average", "pixel average", "mean IoU", "coverage", "wall"})
    EXPECT_THAT(r.out, HasSubstr(row));
  const auto j = read_json(json);
  EXPECT_EQ(j.at("frames"), 3);
  EXPECT_EQ(j.at("semantic").at("frames"), 3);
  for (const char* k : {"pixel_acc", "class_acc", "miou", "coverage", "per_class"}) EXPECT_TRUE(j["semantic"].contains(k)) << k;

  // Without labels there is nothing to evaluate.
  fs::remove_all(seq / "labels");
  const auto none = run_semap({"eval", seq.string(), "--frames", "1", "--quiet"}, dir());
  EXPECT_EQ(none.status, 1);
  EXPECT_THAT(none.err, HasSubstr("no processed frame had ground-truth labels"));
}

TEST_F(CliRunTest, BenchPrintsStageMediansAndFps) {
  const fs::path json = dir() / "bench.json";
  const auto r = run_semap({"bench", "--frames", "3", "--warmup", "1", "--json", json.string(), "--validation"}, dir());
  expect_clean(r);
  for (const char* row : {"cnn", "geometric edge map", "segmentation improvement", "map update", "rendered label map",
                          "probability fusion", "tracking", "end-to-end fps"})
    EXPECT_THAT(r.out, HasSubstr(row));
  const auto j = read_json(json);
  EXPECT_EQ(j.at("frames"), 3);
  EXPECT_EQ(j.at("timed_frames"), 2);
  EXPECT_FALSE(j.contains("semantic"));  // timing only
}

}  // namespace
}  // namespace semap::test
