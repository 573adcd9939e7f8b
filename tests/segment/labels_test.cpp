#include "segment/label_propagation.hpp"
#include "segment/label_table.hpp"

#include <gtest/gtest.h>

#include "gpu/shader_math.hpp"
namespace semap::shader {
#include "common/label.glsl"
}

namespace semap::segment {
namespace {

constexpr auto kNone = LabelTable::kNone;

TEST(LabelTable, CreatesMergesAndRecycles) {
  LabelTable t(3);
  const auto a = t.create(), b = t.create(), c = t.create();
  EXPECT_EQ(a, 0u);
  EXPECT_EQ(c, 2u);
  EXPECT_EQ(t.create(), kNone);  // full: refused and counted, nothing overwritten
  EXPECT_EQ(t.refused(), 1u);
  EXPECT_EQ(t.merge(c, b), b);   // the smaller id survives
  EXPECT_EQ(t.find(c), b);
  EXPECT_EQ(t.merge(b, a), a);
  EXPECT_EQ(t.find(c), a);       // transitively
  // Only label 2 holds surfels; path compression made it point at 0 directly, so 0 stays and
  // 1, which nothing holds or resolves through any more, is freed.
  EXPECT_EQ(t.recycle(std::vector<std::uint32_t>{0, 0, 5}), std::vector<std::uint32_t>{1});
  EXPECT_EQ(t.find(2), a);
  // Nothing holds 2 any more: the rest goes, and ids are reused from the smallest.
  EXPECT_EQ(t.recycle(std::vector<std::uint32_t>{0, 0, 0}).size(), 2u);
  EXPECT_EQ(t.live(), 0u);
  EXPECT_EQ(t.find(2), kNone);
  EXPECT_EQ(t.create(), 0u);
  EXPECT_THROW(t.merge(0, 2), std::invalid_argument);
}

// Frame segments given as a picture of segment ids; roots are each segment's first pixel.
struct Frame {
  ImageSize size;
  std::vector<std::uint32_t> segments, area;
  explicit Frame(ImageSize s, const std::vector<int>& ids) : size(s), segments(s.pixels()), area(s.pixels(), 0) {
    std::vector<std::uint32_t> root_of(64, kNone);
    for (std::uint32_t i = 0; i < s.pixels(); ++i) {
      if (ids[i] < 0) {
        segments[i] = kNone;
        continue;
      }
      if (root_of[ids[i]] == kNone) root_of[ids[i]] = i;
      segments[i] = root_of[ids[i]];
      ++area[segments[i]];
    }
  }
};

std::vector<int> halves(ImageSize s, int left, int right) {
  std::vector<int> ids(s.pixels());
  for (std::uint32_t y = 0; y < s.height; ++y)
    for (std::uint32_t x = 0; x < s.width; ++x) ids[y * s.width + x] = x < s.width / 2 ? left : right;
  return ids;
}

TEST(LabelPropagation, StaticSceneKeepsItsLabels) {
  const ImageSize size{20, 10};
  LabelTable table(16);
  const Frame f(size, halves(size, 0, 1));
  const std::vector<std::uint32_t> empty(size.pixels(), kNone);
  const auto first = propagate_labels(f.segments, f.area, empty, size, table);
  EXPECT_EQ(first.created, 2u);
  // The map now renders the labels the surfels took; the same frame again propagates them.
  auto rendered = first.pixel_labels;
  for (int frame = 0; frame < 5; ++frame) {
    const auto next = propagate_labels(f.segments, f.area, rendered, size, table);
    EXPECT_EQ(next.created, 0u);
    EXPECT_EQ(next.propagated, 2u);
    EXPECT_TRUE(next.merges.empty());
    EXPECT_EQ(next.pixel_labels, first.pixel_labels);
    rendered = next.pixel_labels;
  }
}

// Two map labels rendered side by side (a left of column `split`, b right of it) under one frame
// segment that covers the whole image.
struct TwoLabelsOneSegment {
  ImageSize size{20, 10};
  LabelTable table{16};
  std::uint32_t a = table.create(), b = table.create();
  std::vector<std::uint32_t> rendered;
  Frame whole{size, std::vector<int>(size.pixels(), 0)};
  explicit TwoLabelsOneSegment(std::uint32_t split) : rendered(size.pixels()) {
    for (std::uint32_t i = 0; i < rendered.size(); ++i) rendered[i] = (i % size.width) < split ? a : b;
  }
};

TEST(LabelPropagation, ASegmentCoveringTwoLabelsMergesThem) {
  TwoLabelsOneSegment t(10);
  auto& [size, table, a, b, rendered, whole] = t;
  const auto r = propagate_labels(whole.segments, whole.area, rendered, size, table);
  ASSERT_EQ(r.merges.size(), 1u);
  EXPECT_EQ(r.merges[0], std::make_pair(a, b));
  EXPECT_EQ(table.find(b), a);
  for (auto l : r.pixel_labels) EXPECT_EQ(l, a);
}

TEST(LabelPropagation, AVetoedMergeKeepsBothLabels) {
  // A contact edge with a gap: one frame segment spans the floor's label a and the sofa's label
  // b. Told that the two hold different classes, propagation keeps them apart: the segment takes
  // the label it overlaps most and b stays its own label.
  TwoLabelsOneSegment t(12);
  auto& [size, table, a, b, rendered, whole] = t;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> asked;
  const auto r = propagate_labels(whole.segments, whole.area, rendered, size, table, {},
                                  [&](std::uint32_t x, std::uint32_t y) {
                                    asked.emplace_back(x, y);
                                    return true;
                                  });
  EXPECT_EQ(asked, (std::vector<std::pair<std::uint32_t, std::uint32_t>>{{a, b}}));
  EXPECT_TRUE(r.merges.empty());
  EXPECT_EQ(r.vetoed, 1u);
  EXPECT_EQ(table.find(b), b);
  for (auto l : r.pixel_labels) EXPECT_EQ(l, a);
  // Without the veto the same frame unites them.
  const auto merged = propagate_labels(whole.segments, whole.area, rendered, size, table);
  EXPECT_EQ(merged.merges.size(), 1u);
  EXPECT_EQ(table.find(b), a);
}

TEST(LabelPropagation, UnseenSegmentsGetNewLabelsAndSmallOnesNone) {
  const ImageSize size{20, 10};
  LabelTable table(1);
  std::vector<int> ids = halves(size, 0, 1);
  ids[0] = 2;  // a one-pixel segment
  const Frame f(size, ids);
  const std::vector<std::uint32_t> empty(size.pixels(), kNone);
  const auto r = propagate_labels(f.segments, f.area, empty, size, table);
  EXPECT_EQ(r.small, 1u);
  EXPECT_EQ(r.created, 1u);
  EXPECT_EQ(r.refused, 1u);  // capacity 1: the second segment is refused, not out of bounds
  EXPECT_EQ(r.pixel_labels[0], kNone);
  EXPECT_EQ(r.pixel_labels[1], 0u);
  EXPECT_EQ(r.pixel_labels[size.width - 1], kNone);
  EXPECT_THROW(propagate_labels(f.segments, f.area, std::vector<std::uint32_t>(3), size, table), std::invalid_argument);
}

TEST(LabelObserve, AgreementRaisesDisagreementLowersAndZeroReplaces) {
  using shader::label_observe;
  auto r = label_observe(SEMAP_NO_LABEL, 0, 7, 10);
  EXPECT_EQ(r, glm::uvec2(7, 1));
  r = label_observe(7, 1, 7, 10);
  EXPECT_EQ(r, glm::uvec2(7, 2));
  r = label_observe(7, 2, 3, 10);
  EXPECT_EQ(r, glm::uvec2(7, 1));
  r = label_observe(7, 1, 3, 10);
  EXPECT_EQ(r, glm::uvec2(7, 0));
  r = label_observe(7, 0, 3, 10);
  EXPECT_EQ(r, glm::uvec2(3, 1));
  EXPECT_EQ(label_observe(3, 10, 3, 10), glm::uvec2(3, 10));  // capped
  EXPECT_EQ(label_observe(3, 4, SEMAP_NO_LABEL, 10), glm::uvec2(3, 4));
}

}  // namespace
}  // namespace semap::segment
