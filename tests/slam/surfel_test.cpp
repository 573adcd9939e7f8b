// The surfel map: rendering against its CPU reference, the merge rule when the same frame is
// fused twice, capacity exhaustion, and removal of stale unstable surfels with compaction.
#include "slam/preprocess.hpp"
#include "slam/surfel_map.hpp"
#include "slam/tracker.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"
#include "surfel_map_ways.hpp"
#include "synthetic_scene.hpp"

#include <algorithm>
#include <bit>
#include <random>
#include <string>
#include <tuple>

namespace semap::shader {
#include "common/surfel.glsl"
}

namespace semap::slam {
namespace {

using test::GpuTest;

const ImageSize kSize{161, 121};
const glm::vec4 kK{140.0f, 140.0f, 80.0f, 60.0f};

// Preprocesses an analytic frame at `pose` (exact depth, no filter) and counts pixels that can make surfels.
std::size_t preprocess(gpu::Context& ctx, Preprocess& pre, const Eigen::Isometry3d& pose) {
  const auto f = test::render_synthetic(kSize.width, kSize.height, kK, pose);
  pre.upload(f.depth, f.rgba);
  gpu::CommandStream s(ctx);
  s.begin();
  pre.record(s);
  s.submit();
  s.wait();
  const auto v = pre.level(0).vertices.download(), n = pre.level(0).normals.download();
  std::size_t valid = 0;
  for (std::size_t i = 0; i < v.size(); ++i) valid += v[i].w != 0.0f && n[i].w != 0.0f;
  return valid;
}

void fuse(gpu::Context& ctx, SurfelMap& map, const Preprocess& pre, const Eigen::Isometry3d& pose, std::uint32_t t) {
  gpu::CommandStream s(ctx);
  s.begin();
  map.record_fuse(s, pre.level(0).vertices, pre.level(0).normals, pre.color(), to_glm(pose), t);
  s.submit();
  s.wait();
  map.sync();
}

// Renders the map into the target in a submission of its own and waits for it.
void render(gpu::Context& ctx, SurfelMap& map, RenderTarget& target, const glm::mat4& w2c, float min_conf,
            float footprint, float blend_rel = 0.0f) {
  gpu::CommandStream s(ctx);
  s.begin();
  map.record_render(s, target, w2c, min_conf, footprint, blend_rel);
  s.submit();
  s.wait();
}

PreprocessConfig exact() {
  PreprocessConfig c;
  c.bilateral = false;
  return c;
}

// Random surfels in front of the camera (some back-facing), confidence 0..10.
std::vector<Surfel> random_surfels(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Surfel> surfels(n);
  for (auto& s : surfels) {
    const glm::vec3 p(1.5f * u(rng), 1.0f * u(rng), 2.5f + 1.5f * u(rng));
    const glm::vec3 n = glm::normalize(glm::vec3(0.3f * u(rng), 0.3f * u(rng), -1.0f));
    const glm::vec3 rgb(0.5f + 0.5f * u(rng), 0.5f + 0.5f * u(rng), 0.5f + 0.5f * u(rng));
    s = shader::surfel_new(p, u(rng) > 0.9f ? -n : n, rgb, 0.004f + 0.01f * (u(rng) + 1.0f), 5.0f + 5.0f * u(rng), 0.0f);
  }
  return surfels;
}

// The depth of the winning surfel of each pixel (float bits, all ones where empty), from an
// index image and the surfels' camera-space depth as the splat computes it.
std::vector<std::uint32_t> depth_of(const std::vector<std::uint32_t>& index, std::span<const Surfel> surfels,
                                    const glm::mat4& w2c) {
  std::vector<std::uint32_t> out(index.size(), 0xFFFFFFFFu);
  for (std::size_t i = 0; i < index.size(); ++i)
    if (index[i] != 0xFFFFFFFFu) {
      const float z = glm::vec3(w2c * glm::vec4(glm::vec3(surfels[index[i]].pos_conf), 1.0f)).z;
      out[i] = std::bit_cast<std::uint32_t>(z);
    }
  return out;
}

// Depth words equal to the expected ones up to a few ulps (the device may fuse the transform's
// multiply-adds); all ones must match exactly.
std::size_t depth_mismatches(const std::vector<std::uint32_t>& got, const std::vector<std::uint32_t>& want) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (got[i] == 0xFFFFFFFFu || want[i] == 0xFFFFFFFFu) {
      bad += got[i] != want[i];
      continue;
    }
    bad += std::abs(std::bit_cast<float>(got[i]) - std::bit_cast<float>(want[i])) > 1e-5f;
  }
  return bad;
}

// Both splats (one pass with 64-bit atomics where the device has them, two passes), reading the
// surfels through texel views or storage buffers, against the CPU reference: index exactly,
// depth of the winner, the winner's model vertex, normal, colour and intensity.
class SurfelRenderTest : public SurfelMapWaysTest {};

TEST_P(SurfelRenderTest, MatchesReference) {
  const std::vector<Surfel> surfels = random_surfels(3001, 21);
  const ImageSize size{127, 61};
  const glm::vec4 k{90.0f, 90.0f, 63.0f, 30.0f};
  SurfelMapConfig config = param_config();
  config.capacity = 4000;
  SurfelMap map(ctx(), size, k, config);
  map.upload(surfels);
  EXPECT_EQ(map.one_pass_splat(), config.int64_atomics && ctx().info().int64_atomics);
  const glm::mat4 w2c = to_glm(test::synthetic_pose(0.05, -0.02, 0.1, 3, 2).inverse());
  for (const float footprint : {0.0f, 1.5f, 2.0f}) {
    RenderTarget target(ctx(), size, k);
    target.index.poison();
    target.depth.poison();
    target.vertices.poison();
    target.normals.poison();
    target.colors.poison();
    target.intensity.poison();
    render(ctx(), map, target, w2c, 3.0f, footprint);
    const auto expected = surfel_splat_cpu(surfels, size, k, w2c, 3.0f, footprint, config.near_m, config.far_m);
    const auto got = target.index.download();
    EXPECT_TRUE(test::all_equal<std::uint32_t>(got, expected)) << "footprint " << footprint;
    EXPECT_EQ(depth_mismatches(target.depth.download(), depth_of(expected, surfels, w2c)), 0u) << "footprint " << footprint;
    const auto v = target.vertices.download(), n = target.normals.download(), c = target.colors.download();
    const auto intensity = target.intensity.download();
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < got.size(); ++i) {
      if (got[i] == 0xFFFFFFFFu) {
        ASSERT_EQ(v[i].w, 0.0f);
        ASSERT_EQ(intensity[i], -1.0f);
        continue;
      }
      ++drawn;
      const Surfel& w = surfels[got[i]];
      const glm::vec3 pc = glm::vec3(w2c * glm::vec4(glm::vec3(w.pos_conf), 1.0f));
      ASSERT_NEAR(glm::distance(glm::vec3(v[i]), pc), 0.0f, 1e-5f);
      ASSERT_NEAR(glm::distance(glm::vec3(n[i]), glm::mat3(w2c) * glm::vec3(w.normal_radius)), 0.0f, 1e-5f) << i;
      ASSERT_EQ(c[i], glm::vec4(glm::vec3(w.color_time), w.pos_conf.w)) << i;
      ASSERT_NEAR(intensity[i], 0.299f * w.color_time.r + 0.587f * w.color_time.g + 0.114f * w.color_time.b, 1e-6f) << i;
    }
    EXPECT_GT(drawn, 500u);
  }
}

// A second target drawn in the same pass (other confidence threshold and disc cap) holds what a
// rendering of its own gives, and the first target is unchanged by it; also after a blended
// first target (which takes the two-pass splat).
TEST_P(SurfelRenderTest, SecondTargetMatchesItsOwnRendering) {
  const std::vector<Surfel> surfels = random_surfels(4001, 27);
  const ImageSize size{127, 61};
  const glm::vec4 k{90.0f, 90.0f, 63.0f, 30.0f};
  SurfelMapConfig config = param_config();
  config.capacity = 5000;
  SurfelMap map(ctx(), size, k, config);
  map.upload(surfels);
  const glm::mat4 w2c = to_glm(test::synthetic_pose(-0.04, 0.03, 0.05, -2, 3).inverse());
  for (const float blend : {0.0f, 0.01f}) {
    RenderTarget first(ctx(), size, k), second(ctx(), size, k);
    for (auto* t : {&first, &second}) {
      t->index.poison();
      t->depth.poison();
    }
    const SecondView view{.target = &second, .min_conf = 0.0f, .max_footprint_px = 1.5f};
    SurfelMap::Rendered r;
    test::run_once(ctx(), [&](gpu::CommandStream& s) { r = map.record_render(s, first, w2c, 6.0f, 0.0f, blend, &view); });
    const auto want_first = surfel_splat_cpu(surfels, size, k, w2c, 6.0f, 0.0f, config.near_m, config.far_m);
    const auto want_second = surfel_splat_cpu(surfels, size, k, w2c, 0.0f, 1.5f, config.near_m, config.far_m);
    EXPECT_TRUE(test::all_equal<std::uint32_t>(first.index.download(), want_first)) << "blend " << blend;
    EXPECT_TRUE(test::all_equal<std::uint32_t>(second.index.download(), want_second)) << "blend " << blend;
    EXPECT_EQ(depth_mismatches(second.depth.download(), depth_of(want_second, surfels, w2c)), 0u) << "blend " << blend;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < want_first.size(); ++i) differ += want_first[i] != want_second[i];
    EXPECT_GT(differ, 1000u) << "the two settings must draw different images for the test to mean anything";
    EXPECT_EQ(r.second.target, &second);
    EXPECT_EQ(r.second.map_version, map.version());
    EXPECT_EQ(r.second.max_footprint_px, 1.5f);
  }
  RenderTarget other(ctx(), {64, 32}, k);
  const SecondView bad{.target = &other, .min_conf = 0.0f, .max_footprint_px = 1.5f};
  RenderTarget first(ctx(), size, k);
  gpu::CommandStream s(ctx());
  s.begin();
  EXPECT_THROW(map.record_render(s, first, w2c, 0.0f, 0.0f, 0.0f, &bad), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Splat, SurfelRenderTest, ::testing::Combine(::testing::Bool(), ::testing::Bool()),
                         [](const auto& info) { return surfel_map_ways_name(info, "OnePassWhereInt64Atomics", "TwoPass"); });

// Blended model maps: random surfels (several per pixel, on tilted planes, some back-facing or
// outside the window) against the CPU reference: vertices within 0.05 mm, normals within 1e-4
// (both sums are exact integers; only the final float arithmetic may differ).
TEST_F(GpuTest, BlendedRenderMatchesReference) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Surfel> surfels(6000);
  for (auto& s : surfels) {
    // Three layers 1.5 cm apart: the window (1% of ~2 m) takes one or two of them.
    const float layer = 0.015f * float(int(rng() % 3));
    const glm::vec3 p(1.2f * u(rng), 0.6f * u(rng), 2.0f + 0.2f * u(rng) + layer + 0.003f * u(rng));
    const glm::vec3 n = glm::normalize(glm::vec3(0.4f * u(rng), 0.4f * u(rng), -1.0f));
    s = shader::surfel_new(p, u(rng) > 0.9f ? -n : n, glm::vec3(0.5f), 0.01f, 1.0f + 50.0f * (u(rng) + 1.0f), 0.0f);
  }
  const ImageSize size{64, 40};
  const glm::vec4 k{60.0f, 60.0f, 31.5f, 19.5f};
  SurfelMapConfig config;
  config.capacity = 8000;
  SurfelMap map(ctx(), size, k, config);
  map.upload(surfels);
  const glm::mat4 w2c = to_glm(test::synthetic_pose(0.02, -0.01, 0.05, 2, 1).inverse());
  for (const float footprint : {0.0f, 1.5f}) {
    RenderTarget target(ctx(), size, k);
    target.vertices.poison();
    target.normals.poison();
    target.blend.poison();  // the render must clear its own sums
    render(ctx(), map, target, w2c, 3.0f, footprint, 0.01f);
    const auto expected = surfel_blend_cpu(surfels, size, k, w2c, 3.0f, footprint, config.near_m, config.far_m, 0.01f);
    const auto v = target.vertices.download(), n = target.normals.download();
    std::size_t drawn = 0, blended = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      ASSERT_EQ(v[i].w, expected.vertices[i].w) << "pixel " << i;
      if (v[i].w == 0.0f) continue;
      ++drawn;
      ASSERT_NEAR(glm::distance(glm::vec3(v[i]), glm::vec3(expected.vertices[i])), 0.0f, 5e-5f) << "pixel " << i;
      ASSERT_NEAR(glm::distance(glm::vec3(n[i]), glm::vec3(expected.normals[i])), 0.0f, 1e-4f) << "pixel " << i;
    }
    // The closest surfel's own vertex differs from the blend where others shared the pixel.
    const auto closest = surfel_splat_cpu(surfels, size, k, w2c, 3.0f, footprint, config.near_m, config.far_m);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i].w != 0.0f) {
        const glm::vec3 pc = glm::vec3(w2c * glm::vec4(glm::vec3(surfels[closest[i]].pos_conf), 1.0f));
        blended += std::abs(pc.z - v[i].z) > 1e-3f;
      }
    EXPECT_GT(drawn, size.pixels() / 2) << "footprint " << footprint;
    EXPECT_GT(blended, drawn / 4) << "footprint " << footprint;
  }
}

// The rule on one pixel: surfels within 1% of the closest depth share it by confidence, a surfel
// further behind does not count, and a back-facing one is not drawn at all.
TEST_F(GpuTest, BlendedPixelIsTheConfidenceWeightedMeanInsideTheWindow) {
  const ImageSize size{9, 9};
  const glm::vec4 k{50.0f, 50.0f, 4.0f, 4.0f};
  const glm::vec3 n(0.0f, 0.0f, -1.0f);
  // All on the centre pixel's ray (x = y = 0), fronto-parallel: the blend is a weighted mean depth.
  const std::vector<Surfel> surfels = {
      shader::surfel_new(glm::vec3(0.0f, 0.0f, 2.000f), n, glm::vec3(0.5f), 0.01f, 10.0f, 0.0f),
      shader::surfel_new(glm::vec3(0.0f, 0.0f, 2.012f), n, glm::vec3(0.5f), 0.01f, 30.0f, 0.0f),
      shader::surfel_new(glm::vec3(0.0f, 0.0f, 2.030f), n, glm::vec3(0.5f), 0.01f, 90.0f, 0.0f),  // outside 2 cm
      shader::surfel_new(glm::vec3(0.0f, 0.0f, 1.990f), -n, glm::vec3(0.5f), 0.01f, 90.0f, 0.0f),  // back face
  };
  SurfelMapConfig config;
  config.capacity = 16;
  SurfelMap map(ctx(), size, k, config);
  map.upload(surfels);
  RenderTarget target(ctx(), size, k);
  target.vertices.poison();
  render(ctx(), map, target, glm::mat4(1.0f), 0.0f, 0.0f, 0.01f);
  const auto v = target.vertices.download(), nn = target.normals.download();
  const std::size_t centre = 4 * 9 + 4;
  EXPECT_NEAR(v[centre].z, (10.0f * 2.000f + 30.0f * 2.012f) / 40.0f, 2e-5f);
  EXPECT_NEAR(v[centre].x, 0.0f, 1e-6f);
  EXPECT_NEAR(nn[centre].z, -1.0f, 1e-6f);
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i != centre) {
      EXPECT_EQ(v[i].w, 0.0f) << "pixel " << i;
    }
  }
  EXPECT_THROW(render(ctx(), map, target, glm::mat4(1.0f), 0.0f, 0.0f, 0.5f), std::invalid_argument);
}

TEST_F(GpuTest, FusingTheSameFrameTwiceFollowsTheMergeRule) {
  Preprocess pre(ctx(), kSize, kK, exact());
  const Eigen::Isometry3d pose = test::synthetic_pose(0.1, 0.0, 0.3, -4, 2);
  const std::size_t valid = preprocess(ctx(), pre, pose);
  SurfelMapConfig config;
  config.capacity = 40'000;
  SurfelMap map(ctx(), kSize, kK, config);
  fuse(ctx(), map, pre, pose, 0);
  const auto first = map.download();
  ASSERT_EQ(first.size(), valid) << "one new surfel per valid pixel";
  EXPECT_EQ(map.counts().refused, 0u);
  // Each surfel: the pixel it came from gives its confidence α and radius (independent of the kernel).
  const Eigen::Isometry3d w2c = pose.inverse();
  for (const Surfel& s : first) {
    const Eigen::Vector3d pc = w2c * Eigen::Vector3d(s.pos_conf.x, s.pos_conf.y, s.pos_conf.z);
    const double x = kK.x * pc.x() / pc.z() + kK.z, y = kK.y * pc.y() / pc.z() + kK.w;
    const double cx = (kSize.width - 1) / 2.0, cy = (kSize.height - 1) / 2.0;
    const double gamma2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (cx * cx + cy * cy);
    ASSERT_NEAR(s.pos_conf.w, std::exp(-gamma2 / (2 * 0.6 * 0.6)), 1e-3);
    ASSERT_EQ(s.color_time.w, 0.0f);
  }
  fuse(ctx(), map, pre, pose, 1);
  const auto second = map.download();
  ASSERT_EQ(second.size(), first.size()) << "the same frame again adds no surfels";
  for (std::size_t i = 0; i < first.size(); ++i) {
    ASSERT_NEAR(second[i].pos_conf.w, 2.0f * first[i].pos_conf.w, 1e-5f) << "confidence += α";
    ASSERT_LT(glm::distance(glm::vec3(second[i].pos_conf), glm::vec3(first[i].pos_conf)), 1e-5f);
    ASSERT_NEAR(second[i].normal_radius.w, first[i].normal_radius.w, 1e-7f);
    ASSERT_EQ(second[i].color_time.w, 1.0f) << "marked seen";
    ASSERT_EQ(second[i].label_created.y, 0u) << "creation time kept";
  }
  // The merge rule itself: a measurement halfway between, at equal confidence, lands halfway.
  const Surfel s = shader::surfel_new(glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), 0.01f, 1.0f, 0);
  const Surfel m = shader::surfel_merge(s, glm::vec3(0, 0, 1.02f), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), 0.012f, 1.0f, 3, 1.5f);
  EXPECT_NEAR(m.pos_conf.z, 1.01f, 1e-6f);
  EXPECT_NEAR(m.pos_conf.w, 2.0f, 1e-6f);
  EXPECT_NEAR(m.normal_radius.w, 0.011f, 1e-6f);
  EXPECT_NEAR(m.color_time.g, 0.5f, 1e-6f);
  const Surfel coarse = shader::surfel_merge(s, glm::vec3(0, 0, 1.02f), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0), 0.05f, 1.0f, 3, 1.5f);
  EXPECT_EQ(coarse.pos_conf.z, 1.0f) << "a coarser measurement only adds confidence";
  EXPECT_NEAR(coarse.pos_conf.w, 2.0f, 1e-6f);
}

TEST_F(GpuTest, CapacityExhaustionIsRefusedAndCounted) {
  Preprocess pre(ctx(), kSize, kK, exact());
  const Eigen::Isometry3d pose = test::synthetic_pose(0, 0, 0, 0, 0);
  const std::size_t valid = preprocess(ctx(), pre, pose);
  SurfelMapConfig config;
  config.capacity = 1009;
  SurfelMap map(ctx(), kSize, kK, config);
  fuse(ctx(), map, pre, pose, 0);
  EXPECT_EQ(map.counts().surfels, config.capacity);
  EXPECT_EQ(map.counts().refused, valid - config.capacity);
  const auto surfels = map.download();
  for (const auto& s : surfels) ASSERT_GT(s.pos_conf.w, 0.0f) << "every slot written";
  fuse(ctx(), map, pre, pose, 1);
  EXPECT_EQ(map.counts().surfels, config.capacity) << "still full, never beyond";
  EXPECT_GE(map.counts().refused, valid - config.capacity);
}

TEST_F(GpuTest, CleanupRemovesStaleUnstableSurfelsAndCompacts) {
  std::vector<Surfel> surfels;
  std::vector<bool> keep;
  for (int i = 0; i < 1000; ++i) {
    const float conf = (i % 3 == 0) ? 12.0f : 2.0f;           // stable or not
    const float seen = (i % 5 == 0) ? 10.0f : 95.0f;          // stale or recent at frame 100
    surfels.push_back(shader::surfel_new(glm::vec3(i, 0, 1), glm::vec3(0, 0, -1), glm::vec3(0), 0.01f, conf, seen));
    keep.push_back(conf >= 10.0f || 100.0f - seen <= 30.0f);
  }
  SurfelMapConfig config;
  config.capacity = 1200;
  SurfelMap map(ctx(), kSize, kK, config);
  map.upload(surfels);
  gpu::CommandStream s(ctx());
  s.begin();
  map.record_cleanup(s, 100);
  s.submit();
  s.wait();
  map.sync();
  std::vector<float> expected, got;
  for (std::size_t i = 0; i < surfels.size(); ++i)
    if (keep[i]) expected.push_back(surfels[i].pos_conf.x);
  for (const auto& k : map.download()) got.push_back(k.pos_conf.x);
  std::sort(got.begin(), got.end());
  EXPECT_TRUE(test::all_equal<float>(got, expected));
  EXPECT_EQ(map.counts().removed, surfels.size() - expected.size());
}

}  // namespace
}  // namespace semap::slam
