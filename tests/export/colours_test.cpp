// Class colours follow the DESIGN.md palette; label colours are stable, bright and rarely alike.
#include "export/colours.hpp"

#include <gtest/gtest.h>

#include <set>
#include <tuple>

namespace semap::exporter {
namespace {

bool same(Rgb8 a, Rgb8 b) { return a.r == b.r && a.g == b.g && a.b == b.b; }

TEST(Colours, ClassesUseThePalette) {
  EXPECT_TRUE(same(class_colour(cls::chair), {52, 62, 246}));
  EXPECT_TRUE(same(class_colour(cls::wall), {150, 150, 150}));
  EXPECT_TRUE(same(class_colour(200), {0, 0, 0}));  // outside the palette: unknown
  const std::uint8_t ids[] = {cls::floor, 0};
  const auto rgb = colourise_classes(ids);
  ASSERT_EQ(rgb.size(), 6u);
  EXPECT_EQ(rgb[0], 230);
  EXPECT_EQ(rgb[2], 237);
  EXPECT_EQ(rgb[3] + rgb[4] + rgb[5], 0);
}

TEST(Colours, LabelsAreStableBrightAndDistinct) {
  std::set<std::tuple<int, int, int>> seen;
  for (std::uint32_t l = 0; l < 1000; ++l) {
    const Rgb8 c = label_colour(l);
    EXPECT_TRUE(same(c, label_colour(l)));
    EXPECT_GE(std::min({c.r, c.g, c.b}), 64) << "label " << l;
    if (l > 0) {
      EXPECT_FALSE(same(c, label_colour(l - 1))) << "labels " << l - 1 << " and " << l;
    }
    seen.insert({c.r, c.g, c.b});
  }
  EXPECT_GT(seen.size(), 990u);
  EXPECT_TRUE(same(label_colour(0xFFFFFFFFu), {40, 40, 40}));  // no label
  const std::uint32_t labels[] = {7, 0xFFFFFFFFu};
  const auto rgb = colourise_labels(labels);
  EXPECT_EQ(rgb[0], label_colour(7).r);
  EXPECT_EQ(rgb[3], 40);
}

}  // namespace
}  // namespace semap::exporter
