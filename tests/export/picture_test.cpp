// The pictures made for people: the legend names every class in its palette colour, panels keep
// their pixels, enlargement repeats them, and mismatched inputs are refused.
#include "export/picture.hpp"

#include "base/classes.hpp"

#include <gtest/gtest.h>

namespace semap::exporter {
namespace {

RgbImage filled(int w, int h, Rgb8 c) {
  RgbImage img{w, h, {}};
  for (int i = 0; i < w * h; ++i) img.rgb.insert(img.rgb.end(), {c.r, c.g, c.b});
  return img;
}

bool has_colour(const RgbImage& img, int from_row, Rgb8 c) {
  for (int y = from_row; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = &img.rgb[3 * (std::size_t(y) * img.width + x)];
      if (p[0] == c.r && p[1] == c.g && p[2] == c.b) return true;
    }
  return false;
}

TEST(Picture, LegendKeepsThePictureAndShowsEveryClassColour) {
  for (const int width : {320, 960, 1920}) {
    const RgbImage picture = filled(width, 100, {1, 2, 3});
    const RgbImage out = with_class_legend(picture);
    EXPECT_EQ(out.width, width);
    ASSERT_GT(out.height, 100);
    EXPECT_TRUE(std::equal(picture.rgb.begin(), picture.rgb.end(), out.rgb.begin())) << width;
    for (int c = 1; c < class_count; ++c)
      EXPECT_TRUE(has_colour(out, 100, class_colours[std::size_t(c)])) << class_names[std::size_t(c)] << " at " << width;
  }
}

TEST(Picture, SideBySideKeepsEachPanelUnderItsTitle) {
  const Panel panels[] = {{"a", filled(30, 20, {10, 20, 30})}, {"b", filled(50, 20, {200, 100, 0})}};
  const RgbImage out = side_by_side(panels);
  EXPECT_EQ(out.width, 80);
  ASSERT_GT(out.height, 20);
  const int bar = out.height - 20;
  const auto at = [&](int x, int y) { return &out.rgb[3 * (std::size_t(y) * out.width + x)]; };
  EXPECT_EQ(at(0, bar)[0], 10);
  EXPECT_EQ(at(29, out.height - 1)[2], 30);
  EXPECT_EQ(at(30, bar)[0], 200);
  EXPECT_EQ(at(79, out.height - 1)[1], 100);
  const Panel uneven[] = {{"a", filled(30, 20, {0, 0, 0})}, {"b", filled(30, 21, {0, 0, 0})}};
  EXPECT_THROW(side_by_side(uneven), std::invalid_argument);
  EXPECT_THROW(side_by_side({}), std::invalid_argument);
}

TEST(Picture, EnlargedRepeatsEachPixel) {
  RgbImage img{2, 1, {1, 2, 3, 4, 5, 6}};
  const RgbImage big = enlarged(img, 3);
  ASSERT_EQ(big.width, 6);
  ASSERT_EQ(big.height, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 6; ++x) EXPECT_EQ(big.rgb[3 * (std::size_t(y) * 6 + x)], x < 3 ? 1 : 4) << x << "," << y;
  EXPECT_THROW(enlarged(img, 0), std::invalid_argument);
  EXPECT_THROW(with_class_legend(RgbImage{2, 2, {0, 0, 0}}), std::invalid_argument);  // 1 pixel of bytes for 4
}

}  // namespace
}  // namespace semap::exporter
