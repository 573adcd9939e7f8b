// stats.json carries the DESIGN.md keys with the right shapes; missing figures are null, never NaN.
#include "export/stats_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace semap::exporter {
namespace {

TEST(StatsJson, DesignKeysAndNulls) {
  exporter::RunStats s;
  s.frames = 12;
  s.fps = NAN;
  s.stages_ms = {{"cnn", 120.5}, {"map update", 1.25}};
  s.tracking_failures = 2;
  s.surfels = 1000;
  s.labels = 30;
  s.prob_bytes_segment = 30 * 15 * 4;
  s.prob_bytes_surfel = 1000 * 14 * 4;
  s.device_bytes = 1 << 20;
  s.device = "llvmpipe";
  s.mode = "segment";
  s.warnings = {"skipping an unreadable frame: a\xff.png"};  // invalid UTF-8 survives
  semantic::SemanticSummary sem;
  sem.pixel_acc = 0.8, sem.class_acc = 0.5, sem.miou = 0.4, sem.coverage = 0.9;
  sem.per_class_acc.assign(14, NAN);
  sem.per_class_iou.assign(14, NAN);
  sem.per_class_acc[12] = 0.9, sem.per_class_iou[12] = 0.85;
  s.semantic = sem;
  TrajectoryErrors t;
  t.pairs = 12, t.ate_rmse_m = 0.05, t.rpe_trans_m = 0.01, t.rpe_rot_deg = 0.3;
  s.trajectory = t;

  const auto j = nlohmann::json::parse(stats_json(s));
  for (const char* key : {"frames", "fps", "stages_ms", "tracking_failures", "surfels", "labels", "ate_rmse_m",
                          "rpe_trans_m", "rpe_rot_deg", "semantic", "memory", "device", "mode"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["frames"], 12);
  EXPECT_TRUE(j["fps"].is_null());
  EXPECT_DOUBLE_EQ(j["stages_ms"]["cnn"].get<double>(), 120.5);
  EXPECT_DOUBLE_EQ(j["ate_rmse_m"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(j["semantic"]["miou"].get<double>(), 0.4);
  EXPECT_EQ(j["semantic"]["per_class"].size(), 1u);  // only classes in the ground truth
  EXPECT_DOUBLE_EQ(j["semantic"]["per_class"]["wall"].get<double>(), 0.9);
  EXPECT_EQ(j["memory"]["prob_bytes_surfel"], 56000);
  EXPECT_EQ(j["mode"], "segment");
  EXPECT_EQ(j["warnings"].size(), 1u);
}

TEST(StatsJson, WithoutGroundTruthTheOptionalKeysAreLeftOut) {
  exporter::RunStats s;
  const auto j = nlohmann::json::parse(stats_json(s));
  EXPECT_FALSE(j.contains("semantic"));
  EXPECT_FALSE(j.contains("ate_rmse_m"));
  EXPECT_EQ(j["frames"], 0);
  EXPECT_EQ(j["stop_reason"], "completed");
}

}  // namespace
}  // namespace semap::exporter
