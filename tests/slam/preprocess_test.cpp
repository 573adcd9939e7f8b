// The first preprocessing kernels against their CPU references (random odd-sized inputs,
// poisoned outputs) and against analytic geometry (an independent reference).
#include "slam/depth_metric.hpp"
#include "slam/normal_map.hpp"
#include "slam/vertex_map.hpp"
#include "slam/vertex_pyramid.hpp"
#include "support/compare.hpp"
#include "support/data.hpp"
#include "support/gpu_fixture.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace semap::slam {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

constexpr ImageSize kOdd{127, 61};
constexpr gpu::MapReads kBothReads[] = {gpu::MapReads::automatic, gpu::MapReads::storage};

// The variant a kernel must have dispatched: its input through a texel buffer unless forced to storage.
std::string variant(const std::string& kernel, gpu::MapReads reads) {
  return reads == gpu::MapReads::storage ? kernel : kernel + "_texels";
}
const glm::vec4 kIntrinsics{262.5f, 262.5f, 63.2f, 30.1f};

// Random depth with holes: ~10% invalid, the rest 0.3..6 m with piecewise-smooth structure.
std::vector<float> random_depth(ImageSize size, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> d(size.pixels());
  const float a = 0.3f + 3.0f * u(rng), gx = 0.01f * u(rng), gy = 0.02f * u(rng);
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      float v = a + gx * x + gy * y + 0.002f * u(rng);
      if (u(rng) < 0.1f) v = 0.0f;
      if (u(rng) < 0.05f) v += 0.5f;  // depth edges
      d[std::size_t{y} * size.width + x] = v;
    }
  return d;
}

TEST_F(GpuTest, DepthMetricFromRawMatchesReference) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(variant("slam/depth_metric", reads));
    std::mt19937 rng(7);
    std::vector<std::uint16_t> raw(kOdd.pixels());
    for (auto& r : raw) r = static_cast<std::uint16_t>(rng() % 65536);
    raw[0] = 0;
    raw[1] = 65535;
    raw[2] = 5000;
    const RawDepthFormat format{5000.0f, 65535};
    const DepthRange range{0.2f, 10.0f};
    TypedBuffer<std::uint16_t> in(ctx(), raw.size() + 1, "raw");  // odd pixel count: pad the last word
    in.upload(raw);
    TypedBuffer<float> out(ctx(), raw.size(), "depth");
    out.poison();
    DepthMetric k(ctx(), reads);
    test::run_once(ctx(), [&](auto& s) { k.record_raw(s, in, out, kOdd, format, range); });
    ASSERT_EQ(k.last_kernel(), variant("slam/depth_metric", reads));
    const auto expected = depth_metric_cpu(raw, format, range);
    EXPECT_TRUE(test::all_close(out.download(), expected, 0.0f, 1e-6f));
    EXPECT_EQ(expected[0], 0.0f);
    EXPECT_EQ(expected[1], 0.0f);
    EXPECT_FLOAT_EQ(expected[2], 1.0f);
  }
}

TEST_F(GpuTest, DepthMetricFromFloatMapsNanInfAndRangeToInvalid) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(variant("slam/depth_metric", reads));
    auto d = test::random_floats(kOdd.pixels(), -1.0f, 12.0f, 3);
    d[0] = std::numeric_limits<float>::quiet_NaN();
    d[1] = std::numeric_limits<float>::infinity();
    d[2] = -0.0f;
    const DepthRange range{0.1f, 8.0f};
    TypedBuffer<float> in(ctx(), d.size(), "in"), out(ctx(), d.size(), "out");
    in.upload(d);
    out.poison();
    DepthMetric k(ctx(), reads);
    test::run_once(ctx(), [&](auto& s) { k.record_float(s, in, out, kOdd, range); });
    ASSERT_EQ(k.last_kernel(), variant("slam/depth_metric", reads));
    const auto gpu = out.download();
    EXPECT_TRUE(test::all_close(gpu, depth_metric_cpu(d, range), 0.0f));
    EXPECT_EQ(gpu[0], 0.0f);
    EXPECT_EQ(gpu[1], 0.0f);
    for (float v : gpu) EXPECT_TRUE(v == 0.0f || (v >= range.min_m && v <= range.max_m));
  }
}

TEST_F(GpuTest, VertexAndNormalMapsMatchReference) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(reads == gpu::MapReads::storage ? "storage reads" : "texel reads");
    const auto d = random_depth(kOdd, 11);
    TypedBuffer<float> depth(ctx(), d.size(), "depth");
    TypedBuffer<glm::vec4> vertices(ctx(), d.size(), "vertices"), normals(ctx(), d.size(), "normals");
    depth.upload(d);
    vertices.poison();
    normals.poison();
    VertexMap vm(ctx(), reads);
    NormalMap nm(ctx(), reads);
    test::run_once(ctx(), [&](auto& s) {
      vm.record(s, depth, vertices, kOdd, kIntrinsics);
      nm.record(s, vertices, normals, kOdd);
    });
    ASSERT_EQ(vm.last_kernel(), variant("slam/vertex_map", reads));
    ASSERT_EQ(nm.last_kernel(), variant("slam/normal_map", reads));
    const auto v_cpu = vertex_map_cpu(d, kOdd, kIntrinsics);
    EXPECT_TRUE(test::all_close(vertices.download(), v_cpu, 1e-6f, 1e-5f));
    EXPECT_TRUE(test::all_close(normals.download(), normal_map_cpu(v_cpu, kOdd), 1e-4f, 1e-4f));
  }
}

// Independent check: a tilted plane n·p = c seen by the camera has vertex map on the plane and
// normals equal to ±n (facing the camera) everywhere inside.
TEST_F(GpuTest, PlaneGivesItsAnalyticNormal) {
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, -0.2f, -1.0f));
  const float c = -2.0f;  // plane n·p = c, p = t·ray
  std::vector<float> d(kOdd.pixels());
  for (std::uint32_t y = 0; y < kOdd.height; ++y)
    for (std::uint32_t x = 0; x < kOdd.width; ++x) {
      const glm::vec3 ray((x - kIntrinsics.z) / kIntrinsics.x, (y - kIntrinsics.w) / kIntrinsics.y, 1.0f);
      d[std::size_t{y} * kOdd.width + x] = c / glm::dot(n, ray);  // z of the hit point
    }
  TypedBuffer<float> depth(ctx(), d.size(), "depth");
  TypedBuffer<glm::vec4> vertices(ctx(), d.size(), "vertices"), normals(ctx(), d.size(), "normals");
  depth.upload(d);
  normals.poison();
  VertexMap vm(ctx());
  NormalMap nm(ctx());
  test::run_once(ctx(), [&](auto& s) {
    vm.record(s, depth, vertices, kOdd, kIntrinsics);
    nm.record(s, vertices, normals, kOdd);
  });
  const auto v = vertices.download();
  const auto nn = normals.download();
  for (std::uint32_t y = 1; y + 1 < kOdd.height; ++y)
    for (std::uint32_t x = 1; x + 1 < kOdd.width; ++x) {
      const std::size_t i = std::size_t{y} * kOdd.width + x;
      ASSERT_NEAR(glm::dot(glm::vec3(v[i]), n), c, 1e-4f) << x << "," << y;
      ASSERT_EQ(nn[i].w, 1.0f);
      ASSERT_NEAR(glm::dot(glm::vec3(nn[i]), n), 1.0f, 1e-4f) << x << "," << y;  // n faces the camera (n_z < 0)
    }
  EXPECT_EQ(nn[0].w, 0.0f);  // border
}

TEST_F(GpuTest, VertexPyramidMatchesReferenceOnOddSizes) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(variant("slam/vertex_pyramid", reads));
    for (const ImageSize in : {kOdd, ImageSize{320, 240}, ImageSize{3, 5}}) {
      const auto v = vertex_map_cpu(random_depth(in, in.width), in, kIntrinsics);
      TypedBuffer<glm::vec4> a(ctx(), v.size(), "level0"), b(ctx(), in.half().pixels(), "level1");
      a.upload(v);
      b.poison();
      VertexPyramid k(ctx(), 0.03f, reads);
      test::run_once(ctx(), [&](auto& s) { k.record(s, a, b, in); });
      ASSERT_EQ(k.last_kernel(), variant("slam/vertex_pyramid", reads));
      EXPECT_TRUE(test::all_close(b.download(), vertex_pyramid_cpu(v, in, 0.03f), 1e-6f, 1e-6f)) << in.width;
    }
  }
}

TEST(VertexPyramidRule, DoesNotBlendAcrossEdgesOrInvalid) {
  const glm::vec4 none(0.0f);
  const std::vector<glm::vec4> v = {{0, 0, 1.0f, 1}, {1, 0, 1.02f, 1}, none, none,  //
                                    {0, 1, 1.0f, 1}, {1, 1, 2.0f, 1},  none, none};
  const auto out = vertex_pyramid_cpu(v, {4, 2}, 0.03f);
  ASSERT_EQ(out.size(), 2u);
  // 2.0 is across an edge; the three others are averaged as points.
  EXPECT_NEAR(out[0].x, 1.0f / 3.0f, 1e-6f);
  EXPECT_NEAR(out[0].y, 1.0f / 3.0f, 1e-6f);
  EXPECT_NEAR(out[0].z, (1.0f + 1.02f + 1.0f) / 3.0f, 1e-6f);
  EXPECT_EQ(out[0].w, 1.0f);
  EXPECT_EQ(out[1].w, 0.0f);  // every block point invalid
}

TEST(VertexPyramidRule, MedianReferenceFavoursNoBlockPosition) {
  // The top-left point alone is across the edge: the block keeps the other three, whichever
  // position the lone point takes.
  for (int lone = 0; lone < 4; ++lone) {
    std::vector<glm::vec4> v(4);
    for (int k = 0; k < 4; ++k) v[k] = {float(k % 2), float(k / 2), k == lone ? 3.0f : 1.0f, 1.0f};
    const std::vector<glm::vec4> block = {v[0], v[1], v[2], v[3]};
    const auto out = vertex_pyramid_cpu(block, {2, 2}, 0.03f);
    EXPECT_NEAR(out[0].z, 1.0f, 1e-6f) << lone;
  }
}

// Coarse points stay on the surface: on a steep plane (neighbouring depths farther apart than the
// edge test, so blocks keep only some of their points), every coarse point of every level lies on
// the plane. Averaged depths back-projected through block centres missed it by centimetres.
TEST(VertexPyramidRule, CoarsePointsLieOnASteepPlane) {
  const ImageSize size{64, 48};
  const glm::vec3 n = glm::normalize(glm::vec3(0.0f, -0.97f, -0.25f));  // a floor seen at a grazing angle
  const float c = -1.0f;                                                 // plane n·p = c
  std::vector<float> depth(size.pixels(), 0.0f);
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const glm::vec3 ray((x - kIntrinsics.z) / kIntrinsics.x, (y - kIntrinsics.w) / kIntrinsics.y, 1.0f);
      const float t = c / glm::dot(n, ray);
      if (t > 0.0f && t < 8.0f) depth[std::size_t{y} * size.width + x] = t;
    }
  auto level = vertex_map_cpu(depth, size, kIntrinsics);
  ImageSize s = size;
  std::size_t checked = 0;
  for (int l = 1; l < 3; ++l) {
    level = vertex_pyramid_cpu(level, s, 0.03f);
    s = s.half();
    for (const auto& v : level)
      if (v.w != 0.0f) {
        ASSERT_NEAR(glm::dot(glm::vec3(v), n), c, 1e-4f) << "level " << l;
        ++checked;
      }
  }
  EXPECT_GT(checked, 500u);
}

// A real Kinect frame through the GPU chain, compared with the CPU chain.
TEST_F(GpuTest, RealTumFrameMatchesReference) {
  // Both variants: texel-buffer reads (chosen: the maps fit the device's texel limit) and
  // storage-buffer reads (forced), each against the reference.
  for (const gpu::MapReads reads : kBothReads) {
    SCOPED_TRACE(reads == gpu::MapReads::storage ? "storage reads" : "texel reads");
    SEMAP_NEEDS_DATA("tum-pairs/pair1/dep_prev.png");
    const auto file = test::data_dir() / "tum-pairs" / "pair1" / "dep_prev.png";
    const cv::Mat raw = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(raw.empty()) << file;
    ASSERT_EQ(raw.type(), CV_16UC1);
    const ImageSize size{static_cast<std::uint32_t>(raw.cols), static_cast<std::uint32_t>(raw.rows)};
    std::vector<std::uint16_t> r(raw.begin<std::uint16_t>(), raw.end<std::uint16_t>());
    const RawDepthFormat format{5000.0f, 0};
    const DepthRange range{0.1f, 8.0f};
    const glm::vec4 k{525.0f, 525.0f, 319.5f, 239.5f};
    TypedBuffer<std::uint16_t> in(ctx(), r.size(), "raw");
    in.upload(r);
    TypedBuffer<float> depth(ctx(), r.size(), "depth");
    TypedBuffer<glm::vec4> vertices(ctx(), r.size(), "vertices"), normals(ctx(), r.size(), "normals"),
        half(ctx(), size.half().pixels(), "half");
    depth.poison();
    half.poison();
    normals.poison();
    DepthMetric dm(ctx(), reads);
    VertexMap vm(ctx(), reads);
    NormalMap nm(ctx(), reads);
    VertexPyramid pyr(ctx(), 0.03f, reads);
    test::run_once(ctx(), [&](auto& s) {
      dm.record_raw(s, in, depth, size, format, range);
      vm.record(s, depth, vertices, size, k);
      nm.record(s, vertices, normals, size);
      pyr.record(s, vertices, half, size);
    });
    ASSERT_EQ(pyr.last_kernel(), variant("slam/vertex_pyramid", reads));
    const auto d_cpu = depth_metric_cpu(r, format, range);
    EXPECT_TRUE(test::all_close(depth.download(), d_cpu, 0.0f, 1e-6f));
    const auto v_cpu = vertex_map_cpu(d_cpu, size, k);
    EXPECT_TRUE(test::all_close(vertices.download(), v_cpu, 1e-6f, 1e-5f));
    EXPECT_TRUE(test::all_close(normals.download(), normal_map_cpu(v_cpu, size), 1e-3f, 1e-3f));
    EXPECT_TRUE(test::all_close(half.download(), vertex_pyramid_cpu(v_cpu, size), 1e-6f, 1e-5f));
    std::size_t valid = 0;
    for (float v : d_cpu) valid += v > 0;
    EXPECT_GT(valid, r.size() / 2);  // a real frame is mostly valid
  }
}

}  // namespace
}  // namespace semap::slam
