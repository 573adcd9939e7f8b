// slam/surfel_fuse and slam/surfel_cleanup against their CPU references (surfel_fuse_cpu,
// surfel_cleanup_cpu in engine/slam/surfel_map.cpp), on random maps and frames and on frames of
// the synthetic room. Surfels that already were in the map keep their slots and are compared
// slot for slot; appended and compacted surfels get slots from atomic counters in no defined
// order, so they are matched by where they came from (the pixel, the source id).
#include "slam/preprocess.hpp"
#include "slam/surfel_map.hpp"
#include "slam/tracker.hpp"
#include "support/gpu_fixture.hpp"
#include "surfel_map_ways.hpp"
#include "synthetic_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <tuple>

namespace semap::shader {
#include "common/surfel_fuse.glsl"
}

namespace semap::slam {
namespace {

using test::GpuTest;

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

// slam/surfel_associate offers a surfel to the pixels whose window holds its grid pixel
// (fuse_candidates) instead of searching each pixel's window: on every grid pixel of a frame whose
// sides are no multiple of 3, at every index scale and margin the map accepts, exactly the pixels
// whose window [x·scale − margin, (x + 1)·scale + margin) (clipped to the grid) holds it.
TEST(FuseCandidates, AreThePixelsWhoseWindowHoldsTheGridPixel) {
  const ImageSize size{11, 7};
  std::size_t offers = 0, grid_pixels = 0;
  for (int scale = 1; scale <= 5; ++scale)
    for (int margin = 0; margin <= scale; ++margin)
      for (int qy = 0; qy < int(size.height) * scale; ++qy)
        for (int qx = 0; qx < int(size.width) * scale; ++qx) {
          const shader::FuseCandidates c = shader::fuse_candidates(glm::ivec2(qx, qy), scale, margin, size.width, size.height);
          ++grid_pixels;
          for (int y = 0; y < int(size.height); ++y)
            for (int x = 0; x < int(size.width); ++x) {
              const bool holds = x * scale - margin <= qx && qx < (x + 1) * scale + margin && y * scale - margin <= qy &&
                                 qy < (y + 1) * scale + margin;
              const bool offered = c.lo.x <= x && x <= c.hi.x && c.lo.y <= y && y <= c.hi.y;
              ASSERT_EQ(offered, holds) << "scale " << scale << " margin " << margin << " grid pixel " << qx << "," << qy
                                        << " frame pixel " << x << "," << y;
              offers += offered;
            }
          ASSERT_LE(c.hi.x - c.lo.x, 2) << "more than 3 pixels per axis";
          ASSERT_LE(c.hi.y - c.lo.y, 2);
        }
  EXPECT_GT(offers, grid_pixels);  // margins make most grid pixels offer more than one pixel
}

// The association offers a surfel to at most 3×3 pixels (margin ≤ scale) on grids of scale 1..5:
// other settings are refused by name, not associated wrongly.
TEST_F(GpuTest, IndexScaleAndMarginOutsideTheSearchAreRefused) {
  const ImageSize size{32, 24};
  const glm::vec4 k{30.0f, 30.0f, 16.0f, 12.0f};
  auto refused = [&](std::uint32_t scale, std::uint32_t margin) -> std::string {
    SurfelMapConfig config;
    config.capacity = 1000;
    config.index_scale = scale;
    config.search_margin = margin;
    try {
      SurfelMap map(ctx(), size, k, config);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(refused(6, 3).find("index scale 6"), std::string::npos);
  EXPECT_NE(refused(0, 0).find("index scale 0"), std::string::npos);
  EXPECT_NE(refused(2, 3).find("search margin 3"), std::string::npos);
  EXPECT_EQ(refused(5, 5), "");
  EXPECT_EQ(refused(1, 0), "");
}

struct Frame {
  std::vector<glm::vec4> vertices, normals;  // camera space, w = 0 invalid
  std::vector<std::uint32_t> rgba;
};

// Tolerance of the float fields: merges average metre-scale positions, unit normals and [0, 1]
// colours in float on both sides, where rounding (and fused multiply-adds on the device) differ
// by a few ulps (~1e-7); 1e-5 leaves room for that and is far below any wrong weight. Confidence
// is compared relatively (it sums α = exp(...), whose last bits differ), times and labels exactly.
constexpr float kTol = 1e-5f;

::testing::AssertionResult surfel_near(const Surfel& got, const Surfel& want) {
  const float conf_tol = kTol * std::max(1.0f, std::abs(want.pos_conf.w));
  const bool ok = glm::distance(glm::vec3(got.pos_conf), glm::vec3(want.pos_conf)) <= kTol &&
                  std::abs(got.pos_conf.w - want.pos_conf.w) <= conf_tol &&
                  glm::distance(glm::vec3(got.normal_radius), glm::vec3(want.normal_radius)) <= kTol &&
                  std::abs(got.normal_radius.w - want.normal_radius.w) <= kTol &&
                  glm::distance(glm::vec3(got.color_time), glm::vec3(want.color_time)) <= kTol &&
                  got.color_time.w == want.color_time.w && got.label_created == want.label_created;
  if (ok) return ::testing::AssertionSuccess();
  auto text = [](const Surfel& s) {
    std::ostringstream t;
    t.precision(9);
    for (const glm::vec4 v : {s.pos_conf, s.normal_radius, s.color_time})
      t << "(" << v.x << " " << v.y << " " << v.z << " " << v.w << ") ";
    t << "label " << s.label_created.x << " created " << s.label_created.y;
    return t.str();
  };
  return ::testing::AssertionFailure() << "got " << text(got) << "\n  expected " << text(want);
}

// The pixel an appended surfel came from: its position projected back into the frame (it is
// that pixel's back-projected vertex, so the projection lands within float error of the centre).
std::uint32_t source_pixel(const Surfel& s, const glm::mat4& camera_to_world, glm::vec4 k, ImageSize size) {
  const glm::vec3 pc = glm::vec3(glm::inverse(camera_to_world) * glm::vec4(glm::vec3(s.pos_conf), 1.0f));
  const long x = std::lround(k.x * pc.x / pc.z + k.z), y = std::lround(k.y * pc.y / pc.z + k.w);
  if (x < 0 || y < 0 || x >= long(size.width) || y >= long(size.height)) return kNone;
  return std::uint32_t(y) * size.width + std::uint32_t(x);
}

// A random frame: depth on a tilted, rippled surface with noise (so a pixel's neighbours lie near
// its own surfel and compete for it), random normals up to grazing, some pixels without a vertex
// or without a normal, random colours.
Frame random_frame(ImageSize size, glm::vec4 k, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  Frame f;
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const float d = 1.5f + 0.4f * float(x) / float(size.width) + 0.1f * std::sin(0.3f * float(y)) + 0.002f * u(rng);
      const float valid_v = u(rng) > -0.84f ? 1.0f : 0.0f;  // ~8% without a vertex
      const float valid_n = u(rng) > -0.92f ? 1.0f : 0.0f;  // ~4% without a normal
      f.vertices.emplace_back(d * (float(x) - k.z) / k.x, d * (float(y) - k.w) / k.y, d, valid_v);
      f.normals.emplace_back(glm::normalize(glm::vec3(1.2f * u(rng), 1.2f * u(rng), -1.0f)), valid_n);
      f.rgba.push_back(static_cast<std::uint32_t>(rng()));
    }
  return f;
}

// A map for that frame: surfels near about half of its pixels (some too far along the ray, some
// turned too far to be compatible, fine and coarse radii), some behind the camera or beyond the
// far plane; ids shuffled so they are in no pixel order.
std::vector<Surfel> random_map(const Frame& f, const glm::mat4& c2w, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Surfel> map;
  for (std::size_t i = 0; i < f.vertices.size(); ++i) {
    if (u(rng) < 0.0f) continue;
    const glm::vec3 v(f.vertices[i]);
    const glm::vec3 along = v * (1.0f + 0.025f * u(rng));  // ± 4 cm at 1.7 m: the window is ~2.7 cm
    const glm::vec3 side(0.01f * u(rng), 0.01f * u(rng), 0.0f);
    const glm::vec3 p = glm::vec3(c2w * glm::vec4(along + side, 1.0f));
    // Tilted at random, often beyond the ~37° the kernel accepts (min_normal_cos 0.8).
    const glm::vec3 tilted = glm::vec3(f.normals[i]) + 0.6f * glm::vec3(u(rng), u(rng), u(rng));
    const glm::vec3 n = glm::mat3(c2w) * (glm::length(tilted) > 1e-3f ? glm::normalize(tilted) : glm::vec3(0, 0, -1));
    Surfel s = shader::surfel_new(p, n, glm::vec3(0.5f + 0.5f * u(rng)), 0.01f + 0.05f * (u(rng) + 1.0f),
                                  0.2f + 10.0f * (u(rng) + 1.0f), float(rng() % 10));
    s.label_created = glm::uvec4(rng() % 50, rng() % 10, 0u, 0u);
    map.push_back(s);
  }
  // Behind the camera or beyond far_m (10 m): never associated.
  for (int j = 0; j < 200; ++j)
    map.push_back(shader::surfel_new(glm::vec3(c2w * glm::vec4(u(rng), u(rng), j % 2 ? -1.0f : 30.0f, 1.0f)),
                                     glm::vec3(0, 0, -1), glm::vec3(0.5f), 0.02f, 3.0f, 1.0f));
  std::shuffle(map.begin(), map.end(), rng);
  return map;
}

struct GpuFrame {
  GpuFrame(gpu::Context& ctx, const Frame& f)
      : vertices(ctx, f.vertices.size(), "test vertices"),
        normals(ctx, f.normals.size(), "test normals"),
        rgba(ctx, f.rgba.size(), "test colour") {
    vertices.upload(f.vertices);
    normals.upload(f.normals);
    rgba.upload(f.rgba);
  }
  gpu::TypedBuffer<glm::vec4> vertices, normals;
  gpu::TypedBuffer<std::uint32_t> rgba;
};

// Fuses the frame into a map holding `initial` on the device; every slot past the initial ones is
// poisoned first, so an append that wrote nothing reads back as NaN and fails.
std::vector<Surfel> fuse_on_device(gpu::Context& ctx, SurfelMap& map, std::span<const Surfel> initial, const Frame& f,
                                   const glm::mat4& c2w, std::uint32_t frame) {
  map.surfels().fill_bytes(0xFF);
  map.upload(initial);
  const GpuFrame g(ctx, f);
  test::run_once(ctx, [&](gpu::CommandStream& s) { map.record_fuse(s, g.vertices, g.normals, g.rgba, c2w, frame); });
  map.sync();
  return map.download();
}

// The device's map after fusion against the reference: the old slots one by one; the appended
// ones matched by source pixel. With `all_appended`, every reference append must be present
// (the map had room); otherwise the device's appends are a subset (the rest refused).
void expect_fused_like_reference(const std::vector<Surfel>& got, const FuseReference& want, std::size_t old,
                                 const glm::mat4& c2w, glm::vec4 k, ImageSize size, bool all_appended) {
  ASSERT_GE(got.size(), old);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < old; ++i) {
    const auto r = surfel_near(got[i], want.surfels[i]);
    if (!r && bad++ < 3) ADD_FAILURE() << "surfel " << i << " (old slot): " << r.message();
  }
  EXPECT_EQ(bad, 0u) << "old slots differing from the reference";
  std::map<std::uint32_t, std::size_t> wanted;  // pixel -> index into want.appended
  for (std::size_t j = 0; j < want.appended.size(); ++j) wanted[want.appended_from[j]] = j;
  std::map<std::uint32_t, std::size_t> seen;
  bad = 0;
  for (std::size_t i = old; i < got.size(); ++i) {
    const std::uint32_t pixel = source_pixel(got[i], c2w, k, size);
    const auto w = wanted.find(pixel);
    if (w == wanted.end() || !seen.emplace(pixel, i).second) {
      if (bad++ < 3) ADD_FAILURE() << "appended slot " << i << " from pixel " << pixel << ": no reference append or a second one";
      continue;
    }
    const auto r = surfel_near(got[i], want.appended[w->second]);
    if (!r && bad++ < 3) ADD_FAILURE() << "appended slot " << i << " from pixel " << pixel << ": " << r.message();
  }
  EXPECT_EQ(bad, 0u) << "appended surfels differing from the reference";
  if (all_appended) {
    EXPECT_EQ(got.size() - old, want.appended.size());
  }
}

// Every fusion test runs both associations (the packed words of the one-pass form, 64-bit atomics,
// where the device has them, and the two passes' ids) and both ways of reading the inputs (texel views, and the storage buffers of devices whose views are small).
class SurfelFuseTest : public SurfelMapWaysTest {};

const ImageSize kSize{127, 61};
const glm::vec4 kK{90.0f, 90.0f, 63.0f, 30.0f};

TEST_P(SurfelFuseTest, MatchesReferenceOnRandomMapAndFrame) {
  const Frame f = random_frame(kSize, kK, 31);
  const glm::mat4 c2w = to_glm(test::synthetic_pose(0.05, -0.02, 0.1, 3, 2));
  const std::vector<Surfel> initial = random_map(f, c2w, 32);
  SurfelMapConfig config = param_config();
  config.capacity = std::uint32_t(initial.size() + kSize.pixels());
  const FuseReference want = surfel_fuse_cpu(initial, f.vertices, f.normals, f.rgba, kSize, kK, c2w, 12, config);
  // The input reaches every branch of the kernel, so a wrong branch cannot hide.
  std::cerr << "[surfel fuse] " << want.merged << " merged (" << want.coarser << " coarser), " << want.lost_claim
            << " lost claims, " << want.appended.size() << " appended of " << kSize.pixels() << " pixels\n";
  EXPECT_GT(want.merged - want.coarser, 300u);
  EXPECT_GT(want.coarser, 200u);
  EXPECT_GT(want.lost_claim, 300u);
  EXPECT_GT(want.appended.size(), 300u);

  SurfelMap map(ctx(), kSize, kK, config);
  EXPECT_EQ(map.fuse_reads_texels(), config.texel_reads) << "this device's texel views span the test's ranges";
  const auto got = fuse_on_device(ctx(), map, initial, f, c2w, 12);
  EXPECT_EQ(map.counts().refused, 0u);
  expect_fused_like_reference(got, want, initial.size(), c2w, kK, kSize, true);
}

// The association at index scales other than 4 and margins up to the scale (3×3 pixels offered).
TEST_P(SurfelFuseTest, MatchesReferenceAtOtherIndexScalesAndMargins) {
  const Frame f = random_frame(kSize, kK, 51);
  const glm::mat4 c2w = to_glm(test::synthetic_pose(0.02, 0.03, -0.05, 1, 2));
  const std::vector<Surfel> initial = random_map(f, c2w, 52);
  for (const auto [scale, margin] : {std::pair{1u, 1u}, {2u, 2u}, {3u, 1u}, {4u, 4u}, {5u, 3u}}) {
    SCOPED_TRACE("index scale " + std::to_string(scale) + ", margin " + std::to_string(margin));
    SurfelMapConfig config = param_config();
    config.capacity = std::uint32_t(initial.size() + kSize.pixels());
    config.index_scale = scale;
    config.search_margin = margin;
    const FuseReference want = surfel_fuse_cpu(initial, f.vertices, f.normals, f.rgba, kSize, kK, c2w, 9, config);
    EXPECT_GT(want.merged, 1000u);
    SurfelMap map(ctx(), kSize, kK, config);
    const auto got = fuse_on_device(ctx(), map, initial, f, c2w, 9);
    expect_fused_like_reference(got, want, initial.size(), c2w, kK, kSize, true);
  }
}

TEST_P(SurfelFuseTest, RefusesAppendsPastCapacityLikeReference) {
  const Frame f = random_frame(kSize, kK, 41);
  const glm::mat4 c2w = to_glm(test::synthetic_pose(-0.03, 0.01, 0.0, -2, 1));
  const std::vector<Surfel> initial = random_map(f, c2w, 42);
  SurfelMapConfig config = param_config();
  config.capacity = std::uint32_t(initial.size() + kSize.pixels());
  const FuseReference want = surfel_fuse_cpu(initial, f.vertices, f.normals, f.rgba, kSize, kK, c2w, 5, config);
  const std::size_t room = want.appended.size() / 2 + 1;  // odd on purpose, not a workgroup multiple
  config.capacity = std::uint32_t(initial.size() + room);
  SurfelMap map(ctx(), kSize, kK, config);
  const auto got = fuse_on_device(ctx(), map, initial, f, c2w, 5);
  EXPECT_EQ(map.counts().surfels, config.capacity);
  EXPECT_EQ(map.counts().refused, want.appended.size() - room);
  // Merges do not depend on the room left; which appends got the slots is not defined.
  expect_fused_like_reference(got, want, initial.size(), c2w, kK, kSize, false);
}

// Three frames of the synthetic room: the first makes the map (appends only), the others, from a
// moving camera, merge into it and append where they see new surfaces. The third also needs the
// claims the second released.
TEST_P(SurfelFuseTest, MatchesReferenceOnSyntheticFrames) {
  PreprocessConfig exact;
  exact.bilateral = false;
  const ImageSize size{161, 121};
  const glm::vec4 k{140.0f, 140.0f, 80.0f, 60.0f};
  Preprocess pre(ctx(), size, k, exact);
  SurfelMapConfig config = param_config();
  config.capacity = 80'000;
  SurfelMap map(ctx(), size, k, config);
  std::vector<Surfel> surfels;
  std::uint32_t t = 0;
  for (const Eigen::Isometry3d& pose :
       {test::synthetic_pose(0.1, 0.0, 0.3, -4, 2), test::synthetic_pose(0.13, 0.02, 0.26, -2.5, 3),
        test::synthetic_pose(0.11, 0.0, 0.3, -4, 1.5)}) {
    const auto rendered = test::render_synthetic(size.width, size.height, k, pose);
    pre.upload(rendered.depth, rendered.rgba);
    test::run_once(ctx(), [&](gpu::CommandStream& s) { pre.record(s); });
    Frame f{pre.level(0).vertices.download(), pre.level(0).normals.download(),
            std::vector<std::uint32_t>(size.pixels())};
    pre.color().read(std::as_writable_bytes(std::span(f.rgba)));
    const glm::mat4 c2w = to_glm(pose);
    const FuseReference want = surfel_fuse_cpu(surfels, f.vertices, f.normals, f.rgba, size, k, c2w, t, config);
    if (t == 0) {
      EXPECT_EQ(want.merged, 0u);
      EXPECT_GT(want.appended.size(), size.pixels() / 2);
    } else {
      EXPECT_GT(want.merged, size.pixels() / 3) << "the moved camera sees most of the map's surfaces";
      EXPECT_GT(want.appended.size(), 100u) << "and some new ones";
    }
    const auto got = fuse_on_device(ctx(), map, surfels, f, c2w, t);
    SCOPED_TRACE("frame " + std::to_string(t));
    expect_fused_like_reference(got, want, surfels.size(), c2w, k, size, true);
    surfels = got;  // the next frame fuses into the device's map, in the device's slot order
    ++t;
  }
}

INSTANTIATE_TEST_SUITE_P(IndexMap, SurfelFuseTest, ::testing::Combine(::testing::Bool(), ::testing::Bool()),
                         [](const auto& info) { return surfel_map_ways_name(info, "PackedWhereInt64Atomics", "Ids"); });

// Cleanup recorded after a fusion in the same submission, as DenseSlam does: the host then knows
// only an upper bound of the count, and the remap entries past the live count must say "removed".
// Both ways of reading the source (texel views, storage buffers): copied bit for bit, the small
// integers of the label row included (a float view could flush them as denormals).
class SurfelCleanupTest : public GpuTest, public ::testing::WithParamInterface<bool> {};

TEST_P(SurfelCleanupTest, MatchesReference) {
  std::mt19937 rng(51);
  std::vector<Surfel> initial(1237);
  const std::uint32_t frame = 100;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    // Around both thresholds, hitting each exactly now and then.
    const float conf = rng() % 7 == 0 ? 10.0f : 2.0f + 12.0f * float(rng() % 1000) / 1000.0f;
    const float seen = rng() % 7 == 0 ? float(frame - 30) : float(frame) - float(rng() % 80);
    initial[i] = shader::surfel_new(glm::vec3(float(i), 0.5f, 1.0f), glm::vec3(0, 0, -1), glm::vec3(0.25f), 0.01f,
                                    conf, seen);
    initial[i].label_created = glm::uvec4(std::uint32_t(i) % 17, std::uint32_t(i) % 5, 0u, 0u);
  }
  SurfelMapConfig config;
  config.capacity = 4000;
  config.texel_reads = GetParam();
  const std::vector<std::uint32_t> kept = surfel_cleanup_cpu(initial, frame, config);
  ASSERT_GT(kept.size(), initial.size() / 4);
  ASSERT_LT(kept.size(), initial.size() * 3 / 4);

  SurfelMap map(ctx(), kSize, kK, config);
  // Poison the compaction's destination (the array the next cleanup writes into): swap once on
  // the empty map, poison, then load the surfels into the other array.
  map.surfels().fill_bytes(0xFF);
  test::run_once(ctx(), [&](gpu::CommandStream& s) { map.record_cleanup(s, 0); });
  map.sync();
  map.upload(initial);
  // 0xFF bytes would read as "removed" (0xFFFFFFFF): another pattern, so a missing write shows.
  const_cast<gpu::Buffer&>(map.remap()).fill_bytes(0x5A);
  // A frame without a single valid pixel: the fusion changes nothing but leaves the host with only
  // an upper bound of the count (live count + pixels) when the cleanup is recorded.
  Frame empty{std::vector<glm::vec4>(kSize.pixels(), glm::vec4(0.0f)),
              std::vector<glm::vec4>(kSize.pixels(), glm::vec4(0.0f)), std::vector<std::uint32_t>(kSize.pixels(), 0u)};
  const GpuFrame g(ctx(), empty);
  test::run_once(ctx(), [&](gpu::CommandStream& s) {
    map.record_fuse(s, g.vertices, g.normals, g.rgba, glm::mat4(1.0f), frame);
    map.record_cleanup(s, frame);
  });
  map.sync();
  EXPECT_EQ(map.counts().surfels, kept.size());
  EXPECT_EQ(map.counts().removed, initial.size() - kept.size());
  ASSERT_EQ(map.remap_count(), std::min<std::size_t>(initial.size() + kSize.pixels(), config.capacity));
  const auto got = map.download();
  std::vector<std::uint32_t> remap(map.remap_count());
  map.remap().read(std::as_writable_bytes(std::span(remap)));
  // Kept surfels are copied unchanged, each into its own slot; every slot is taken exactly once.
  std::vector<bool> keep(initial.size(), false), slot_taken(got.size(), false);
  for (const std::uint32_t id : kept) keep[id] = true;
  std::size_t bad = 0;
  for (std::uint32_t id = 0; id < remap.size(); ++id) {
    if (id >= initial.size() || !keep[id]) {
      if (remap[id] != kNone && bad++ < 3) ADD_FAILURE() << "id " << id << " removed or past the count, remap " << remap[id];
      continue;
    }
    const std::uint32_t slot = remap[id];
    if (slot >= got.size() || slot_taken[slot] || std::memcmp(&got[slot], &initial[id], sizeof(Surfel)) != 0) {
      if (bad++ < 3) ADD_FAILURE() << "kept id " << id << " -> slot " << slot << ": out of range, taken twice or changed";
      continue;
    }
    slot_taken[slot] = true;
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(std::count(slot_taken.begin(), slot_taken.end(), true), std::ptrdiff_t(got.size()));
}

INSTANTIATE_TEST_SUITE_P(Reads, SurfelCleanupTest, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "Texels" : "Storage"; });

}  // namespace
}  // namespace semap::slam

namespace semap::slam {
namespace {

// Not a check: the fusion's time with the one-pass association (64-bit atomics) and the two-pass one
// on the same frames, interleaved in one process so that the machine's load
// hits both alike (wall clock of each submission). Run with --gtest_also_run_disabled_tests
// --gtest_filter='*FusionTiming*'.
TEST_F(GpuTest, DISABLED_FusionTiming) {
  PreprocessConfig exact;
  exact.bilateral = false;
  const ImageSize size{320, 240};
  const glm::vec4 k{280.0f, 280.0f, 160.0f, 120.0f};
  Preprocess pre(ctx(), size, k, exact);
  std::vector<SurfelMap> maps;
  for (const bool packed : {true, false}) {
    SurfelMapConfig config;
    config.capacity = 600'000;
    config.int64_atomics = packed;
    config.cleanup_interval = 0;
    maps.emplace_back(ctx(), size, k, config);
  }
  std::vector<std::vector<double>> ms(2);
  for (int t = 0; t < 20; ++t) {
    const auto pose = test::synthetic_pose(0.1 + 0.003 * t, 0.0, 0.3, -4 + 0.2 * t, 2);
    const auto rendered = test::render_synthetic(size.width, size.height, k, pose);
    pre.upload(rendered.depth, rendered.rgba);
    test::run_once(ctx(), [&](gpu::CommandStream& s) { pre.record(s); });
    for (int m = 0; m < 2; ++m) {
      const int which = (t % 2) ? 1 - m : m;
      const auto t0 = std::chrono::steady_clock::now();
      test::run_once(ctx(), [&](gpu::CommandStream& s) {
        maps[which].record_fuse(s, pre.level(0).vertices, pre.level(0).normals, pre.color(), to_glm(pose), t);
      });
      if (t >= 4) ms[which].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      maps[which].sync();
    }
  }
  for (int m = 0; m < 2; ++m) {
    std::sort(ms[m].begin(), ms[m].end());
    std::cerr << "[fusion timing] " << (m == 0 ? "packed (one-pass splat)" : "ids (two-pass splat)") << ": median "
              << ms[m][ms[m].size() / 2] << " ms, " << maps[m].counts().surfels << " surfels\n";
  }
}

}  // namespace
}  // namespace semap::slam
