#include "base/classes.hpp"
#include "semantic/block_fusion.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"

#include <cmath>
#include <numeric>
#include <random>

namespace semap::semantic {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

constexpr std::uint32_t kClasses = class_count;

// A rendered label map: rectangles of labels (segments) over a φ background, some label ids
// beyond the table capacity (which must be ignored, never written out of bounds).
std::vector<std::uint32_t> random_label_map(ImageSize size, std::uint32_t labels, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint32_t> L(size.pixels(), kNoLabel);
  for (int r = 0; r < 40; ++r) {
    const std::uint32_t x0 = rng() % size.width, y0 = rng() % size.height;
    const std::uint32_t w = 3 + rng() % 60, h = 3 + rng() % 40, l = rng() % (labels + 3);
    for (std::uint32_t y = y0; y < std::min(size.height, y0 + h); ++y)
      for (std::uint32_t x = x0; x < std::min(size.width, x0 + w); ++x) L[std::size_t{y} * size.width + x] = l;
  }
  return L;
}

TEST_F(GpuTest, SegmentFusionMatchesEquationsFiveToEightOverFrames) {
  const ImageSize size{320, 240};
  const std::uint32_t capacity = 50, labels = 50;
  LabelProbabilities table(ctx(), capacity, kClasses);
  BlockFusion fusion(ctx());
  TypedBuffer<std::uint32_t> L(ctx(), size.pixels(), "label map");
  TypedBuffer<float> prob(ctx(), 40 * 30 * kClasses, "prob");
  std::vector<float> P(capacity * kClasses, 0.0f), gamma(capacity, 0.0f);
  gpu::CommandStream s(ctx());
  for (std::uint32_t frame = 0; frame < 4; ++frame) {
    const auto l = random_label_map(size, labels - 3, 100 + frame);
    const auto p = test::random_distributions(kClasses, 40 * 30, 200 + frame);
    L.upload(l);
    prob.upload(p);
    s.begin();
    fusion.record(s, L, prob, table, size, labels);
    s.submit();
    s.wait();
    block_fusion_cpu(l, p, size, 8, kClasses, P, gamma);
    // Fixed-point accumulation (1/65536 per block term) bounds the difference.
    ASSERT_TRUE(test::all_close(table.probabilities().download(), P, 2e-4f)) << "frame " << frame;
    ASSERT_TRUE(test::all_close(table.confidence().download(), gamma, 1e-3f, 1e-4f)) << "frame " << frame;
  }
  // Distributions of observed labels are normalised; unobserved ones stay at 0 (Γ = 0).
  const auto gp = table.probabilities().download();
  const auto gg = table.confidence().download();
  int observed = 0;
  for (std::uint32_t l = 0; l < capacity; ++l) {
    const float z = std::accumulate(gp.begin() + l * kClasses, gp.begin() + (l + 1) * kClasses, 0.0f);
    if (gg[l] > 0) {
      ++observed;
      EXPECT_NEAR(z, 1.0f, 1e-4f) << "label " << l;
    } else {
      EXPECT_EQ(z, 0.0f);
    }
  }
  EXPECT_GT(observed, 10);
  // The accumulators are left empty for the next frame.
  for (auto v : table.gamma_sum().download()) ASSERT_EQ(v, 0u);
}

TEST_F(GpuTest, BlockWeightsSplitAMixedBlock) {
  // One 8×8 block: 48 pixels of label 0, 16 of label 1 → γ0 = 0.75, γ1 = 0.25.
  const ImageSize size{8, 8};
  std::vector<std::uint32_t> l(64, 0);
  for (int i = 48; i < 64; ++i) l[i] = 1;
  std::vector<float> p(kClasses, 0.0f);
  p[5] = 1.0f;
  LabelProbabilities table(ctx(), 4, kClasses);
  BlockFusion fusion(ctx());
  TypedBuffer<std::uint32_t> L(ctx(), 64, "label map");
  TypedBuffer<float> prob(ctx(), kClasses, "prob");
  L.upload(l);
  prob.upload(p);
  gpu::CommandStream s(ctx());
  s.begin();
  fusion.record(s, L, prob, table, size, 4);
  s.submit();
  s.wait();
  const auto g = table.confidence().download();
  EXPECT_NEAR(g[0], 0.75f, 1e-4f);
  EXPECT_NEAR(g[1], 0.25f, 1e-4f);
  EXPECT_EQ(g[2], 0.0f);
  EXPECT_NEAR(table.probabilities().download()[0 * kClasses + 5], 1.0f, 1e-4f);
}

TEST(LabelMerge, ConservesGammaWeightedMass) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> P(3 * kClasses), gamma = {2.5f, 0.0f, 7.0f};
  for (auto& x : P) x = u(rng);
  for (int l = 0; l < 3; ++l) {
    const float z = std::accumulate(P.begin() + l * kClasses, P.begin() + (l + 1) * kClasses, 0.0f);
    for (std::uint32_t c = 0; c < kClasses; ++c) P[l * kClasses + c] /= z;
  }
  std::vector<float> mass(kClasses);
  for (std::uint32_t c = 0; c < kClasses; ++c) mass[c] = gamma[0] * P[c] + gamma[2] * P[2 * kClasses + c];
  merge_labels_cpu(P, gamma, kClasses, 0, 2);
  EXPECT_FLOAT_EQ(gamma[0], 9.5f);
  EXPECT_EQ(gamma[2], 0.0f);
  float z = 0;
  for (std::uint32_t c = 0; c < kClasses; ++c) {
    EXPECT_NEAR(gamma[0] * P[c], mass[c], 1e-5f);
    z += P[c];
  }
  EXPECT_NEAR(z, 1.0f, 1e-5f);
}

TEST_F(GpuTest, SegmentFusionRejectsBadShapes) {
  LabelProbabilities table(ctx(), 4, kClasses);
  BlockFusion fusion(ctx());
  TypedBuffer<std::uint32_t> L(ctx(), 100 * 80, "label map");
  TypedBuffer<float> prob(ctx(), 12 * 10 * kClasses, "prob");
  gpu::CommandStream s(ctx());
  s.begin();
  EXPECT_THROW(fusion.record(s, L, prob, table, {100, 80}, 4), std::invalid_argument);
  EXPECT_THROW(fusion.record(s, L, prob, table, {96, 80}, 5), std::out_of_range);
  fusion.record(s, L, prob, table, {96, 80}, 4);
  s.submit();
  s.wait();
}

}  // namespace
}  // namespace semap::semantic
