#include "segment/components.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"

#include <opencv2/imgproc.hpp>

#include <map>
#include <random>
#include <utility>

namespace semap::segment {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

// Random edge maps with structure: lines (long thin edges, like B) plus scattered edge pixels.
std::vector<std::uint32_t> random_edges(ImageSize size, std::uint32_t seed, int density_percent) {
  std::mt19937 rng(seed);
  std::vector<std::uint32_t> e(size.pixels(), 0);
  for (auto& x : e) x = static_cast<int>(rng() % 100) < density_percent;
  for (int line = 0; line < 12; ++line) {
    const bool horizontal = rng() % 2;
    const std::uint32_t at = rng() % (horizontal ? size.height : size.width);
    for (std::uint32_t t = 0; t < (horizontal ? size.width : size.height); ++t)
      e[horizontal ? at * size.width + t : t * size.width + at] = 1;
  }
  return e;
}

// Both label images describe the same partition of the non-edge pixels.
::testing::AssertionResult same_partition(const std::vector<std::uint32_t>& ours, const cv::Mat& cv_labels,
                                          const std::vector<std::uint32_t>& edges) {
  std::map<std::uint32_t, int> to_cv;
  std::map<int, std::uint32_t> to_ours;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const int c = cv_labels.at<int>(static_cast<int>(i));
    if (edges[i]) {
      if (ours[i] != kNoLabel || c != 0) return ::testing::AssertionFailure() << "edge pixel " << i << " labelled";
      continue;
    }
    const auto [a, new_a] = to_cv.emplace(ours[i], c);
    const auto [b, new_b] = to_ours.emplace(c, ours[i]);
    if (a->second != c || b->second != ours[i])
      return ::testing::AssertionFailure() << "pixel " << i << " splits or joins components";
  }
  return ::testing::AssertionSuccess() << to_cv.size() << " components";
}

// segment::Components on the device over `edges`, its outputs poisoned first: (labels, area).
std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>> run_components(gpu::Context& ctx,
                                                                                  const std::vector<std::uint32_t>& edges,
                                                                                  ImageSize size) {
  TypedBuffer<std::uint32_t> eb(ctx, size.pixels(), "edges"), labels(ctx, size.pixels(), "labels"),
      area(ctx, size.pixels(), "area");
  eb.upload(edges);
  labels.poison();
  area.poison();
  Components k(ctx);
  gpu::CommandStream s(ctx);
  s.begin();
  k.record(s, eb, labels, area, size);
  s.submit();
  s.wait();
  return {labels.download(), area.download()};
}

class ComponentsTest : public GpuTest, public ::testing::WithParamInterface<std::tuple<ImageSize, int>> {};

TEST_P(ComponentsTest, MatchReferenceAndOpenCv) {
  const auto [size, density] = GetParam();
  const auto edges = random_edges(size, size.width + density, density);
  const auto [gpu, a] = run_components(ctx(), edges, size);
  const auto cpu = components_cpu(edges, size);
  EXPECT_TRUE(test::all_equal<std::uint32_t>(gpu, cpu));

  // Independent reference: OpenCV's connected components of the non-edge mask.
  cv::Mat mask(static_cast<int>(size.height), static_cast<int>(size.width), CV_8U);
  for (std::size_t i = 0; i < edges.size(); ++i) mask.data[i] = edges[i] ? 0 : 255;
  cv::Mat cv_labels;
  const int n = cv::connectedComponents(mask, cv_labels, 4, CV_32S);
  const auto partition = same_partition(gpu, cv_labels, edges);
  EXPECT_TRUE(partition);

  // Areas: one count per root, summing to the non-edge pixels.
  std::map<std::uint32_t, std::uint32_t> expected;
  for (auto l : cpu)
    if (l != kNoLabel) ++expected[l];
  EXPECT_EQ(static_cast<int>(expected.size()), n - 1);
  for (const auto& [root, count] : expected) ASSERT_EQ(a[root], count) << "root " << root;
}

INSTANTIATE_TEST_SUITE_P(OddSizes, ComponentsTest,
                         ::testing::Combine(::testing::Values(ImageSize{127, 61}, ImageSize{320, 240}, ImageSize{1, 9}),
                                            ::testing::Values(5, 35, 60)));

// A serpentine: open columns joined alternately at the top and bottom rows, so inside every
// 8×8 tile the component is one path of ~36 pixels, the longest walk the local pass's flood
// has to make (and, across tiles, one component that merge must chain through every tile).
TEST_F(GpuTest, ComponentsFollowASerpentineThroughEveryTile) {
  const ImageSize size{64, 24};
  std::vector<std::uint32_t> edges(size.pixels(), 0);
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 1; x < size.width; x += 2) {
      const std::uint32_t gap = (x / 2) % 2 == 0 ? size.height - 1 : 0;
      edges[y * size.width + x] = y != gap;
    }
  const auto [gpu, a] = run_components(ctx(), edges, size);
  EXPECT_TRUE(test::all_equal<std::uint32_t>(gpu, components_cpu(edges, size)));
  std::uint32_t open = 0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (edges[i]) continue;
    ++open;
    EXPECT_EQ(gpu[i], 0u) << "pixel " << i << " is not on the one path";
  }
  EXPECT_EQ(a[0], open);
}

TEST(ComponentsRule, RootIsTheSmallestIndex) {
  // A U shape: the two arms meet only at the bottom, so merging must go through the base.
  const std::vector<std::uint32_t> e = {0, 1, 0,  //
                                        0, 1, 0,  //
                                        0, 0, 0};
  const auto l = components_cpu(e, {3, 3});
  for (std::size_t i = 0; i < l.size(); ++i) EXPECT_EQ(l[i], e[i] ? kNoLabel : 0u) << i;
}

}  // namespace
}  // namespace semap::segment
