#include "semantic/semantic_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace semap::semantic {
namespace {

TEST(SemanticMetrics, MatchHandComputedValues) {
  // classes: 0 unknown, 1, 2, 3. Ten pixels:
  //   truth 1 ×4: predicted 1, 1, 2, 0 (one miss, one unpredicted)
  //   truth 2 ×3: predicted 2, 2, 2
  //   truth 3 ×1: predicted 1
  //   truth 0 ×2: predicted 3, 1 (ignored entirely)
  const std::vector<std::uint8_t> truth = {1, 1, 1, 1, 2, 2, 2, 3, 0, 0};
  const std::vector<std::uint8_t> pred = {1, 1, 2, 0, 2, 2, 2, 1, 3, 1};
  SemanticMetrics m(4);
  m.add(pred, truth);
  const auto s = m.summary();
  EXPECT_EQ(s.pixels, 8u);
  EXPECT_DOUBLE_EQ(s.pixel_acc, 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(s.per_class_acc[1], 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.per_class_acc[2], 1.0);
  EXPECT_DOUBLE_EQ(s.per_class_acc[3], 0.0);
  EXPECT_TRUE(std::isnan(s.per_class_acc[0]));
  EXPECT_DOUBLE_EQ(s.class_acc, (0.5 + 1.0 + 0.0) / 3.0);
  // IoU: class 1: hit 2, row 4, column 3 (two from truth 1, one from truth 3) → 2 / 5.
  //      class 2: hit 3, row 3, column 4 → 3 / 4. class 3: 0.
  EXPECT_DOUBLE_EQ(s.per_class_iou[1], 2.0 / 5.0);
  EXPECT_DOUBLE_EQ(s.per_class_iou[2], 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(s.miou, (0.4 + 0.75 + 0.0) / 3.0);
  EXPECT_DOUBLE_EQ(s.coverage, 7.0 / 8.0);
}

TEST(SemanticMetrics, AccumulatesFramesAndRejectsSizeMismatch) {
  SemanticMetrics m(14);
  const std::vector<std::uint8_t> truth(100, 12);
  std::vector<std::uint32_t> pred(100, 12);
  m.add(pred, truth);
  pred.assign(100, 99);  // out of range: no prediction
  m.add(pred, truth);
  const auto s = m.summary();
  EXPECT_EQ(s.frames, 2u);
  EXPECT_DOUBLE_EQ(s.pixel_acc, 0.5);
  EXPECT_DOUBLE_EQ(s.coverage, 0.5);
  EXPECT_THROW(m.add(std::vector<std::uint32_t>(3), truth), std::invalid_argument);
}

TEST(SemanticMetrics, MergeEqualsAddingEveryFrameToOne) {
  const std::vector<std::uint8_t> truth_a{1, 1, 2, 0}, truth_b{2, 3, 3, 1};
  const std::vector<std::uint8_t> pred_a{1, 2, 2, 5}, pred_b{0, 3, 1, 1};
  SemanticMetrics a(14), b(14), both(14);
  a.add(pred_a, truth_a);
  b.add(pred_b, truth_b);
  both.add(pred_a, truth_a);
  both.add(pred_b, truth_b);
  a.merge(b);
  EXPECT_EQ(a.confusion(), both.confusion());
  EXPECT_EQ(a.summary().frames, 2u);
  EXPECT_DOUBLE_EQ(a.summary().miou, both.summary().miou);
  EXPECT_THROW(a.merge(SemanticMetrics(5)), std::invalid_argument);
}

}  // namespace
}  // namespace semap::semantic
