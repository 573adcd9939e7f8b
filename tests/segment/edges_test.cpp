#include "segment/geometric_edges.hpp"
#include "segment/semantic_edges.hpp"
#include "slam/normal_map.hpp"
#include "slam/vertex_map.hpp"
#include "support/compare.hpp"
#include "support/data.hpp"
#include "support/gpu_fixture.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <random>

namespace semap::shader {
#include "common/edges.glsl"
}

namespace semap::segment {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

// A floor seen at an angle with a box standing on it: the box's base meets the floor in a
// concave junction (an edge), the floor far from the box is not.
struct BoxScene {
  ImageSize size{127, 61};
  glm::vec4 k{100.0f, 100.0f, 63.0f, 30.0f};
  std::vector<float> depth;
  std::uint32_t base_row = 0;  // image row of the box's front base edge
  BoxScene() {
    depth.resize(size.pixels());
    // Camera 1 m above a floor y = 1 (y down), looking along +z and 20° down.
    const float pitch = 0.35f, c = std::cos(pitch), s = std::sin(pitch);
    for (std::uint32_t y = 0; y < size.height; ++y)
      for (std::uint32_t x = 0; x < size.width; ++x) {
        const glm::vec3 r_cam((x - k.z) / k.x, (y - k.w) / k.y, 1.0f);
        const glm::vec3 r(r_cam.x, c * r_cam.y + s * r_cam.z, -s * r_cam.y + c * r_cam.z);  // world ray
        float t = 1e9f;
        if (r.y > 1e-6f) t = 1.0f / r.y;  // floor
        // Box x ∈ [-0.3, 0.3], y ∈ [0.6, 1], front face z = 2.5: hit on the front face?
        const float tf = 2.5f / r.z;
        const glm::vec3 pf = tf * r;
        if (pf.x > -0.3f && pf.x < 0.3f && pf.y > 0.6f && pf.y < 1.0f && tf < t) t = tf;
        depth[std::size_t{y} * size.width + x] = t * r_cam.z;  // camera z of the hit
      }
    // Row where the front base (y = 1, z = 2.5) projects.
    const glm::vec3 base(0.0f, 1.0f, 2.5f);
    const float yc = c * base.y - s * base.z, zc = s * base.y + c * base.z;
    base_row = static_cast<std::uint32_t>(std::lround(k.y * yc / zc + k.w));
  }
};

TEST_F(GpuTest, GeometricEdgesMatchReferenceAndFindTheConcaveJunction) {
  BoxScene scene;
  const auto v = slam::vertex_map_cpu(scene.depth, scene.size, scene.k);
  const auto n = slam::normal_map_cpu(v, scene.size);
  TypedBuffer<glm::vec4> vb(ctx(), v.size(), "vertices"), nb(ctx(), n.size(), "normals");
  TypedBuffer<std::uint32_t> edges(ctx(), v.size(), "edges");
  vb.upload(v);
  nb.upload(n);
  edges.poison();
  const GeometricEdgeConfig config;
  const auto cpu = geometric_edges_cpu(v, n, scene.size, config);
  for (const bool texels : {true, false}) {  // both variants: texel views, storage buffers
    SCOPED_TRACE(texels ? "texel reads" : "storage reads");
    edges.poison();
    GeometricEdges k(ctx(), texels);
    EXPECT_EQ(k.reads_texels(scene.size), texels);
    test::run_once(ctx(), [&](auto& s) { k.record(s, vb, nb, edges, scene.size, config); });
    EXPECT_TRUE(test::all_equal<std::uint32_t>(edges.download(), cpu));
  }
  const std::uint32_t cx = scene.size.width / 2;
  // Along the base, within a pixel of the projected junction, there is an edge.
  bool junction = false;
  for (std::uint32_t y = scene.base_row - 1; y <= scene.base_row + 1; ++y)
    junction = junction || cpu[std::size_t{y} * scene.size.width + cx] == 1;
  EXPECT_TRUE(junction) << "no edge at the box's base, row " << scene.base_row;
  // Well inside the box face and the floor: no edges.
  EXPECT_EQ(cpu[std::size_t{scene.base_row - 4} * scene.size.width + cx], 0u);
  EXPECT_EQ(cpu[std::size_t{scene.size.height - 3} * scene.size.width + 10], 0u);
  // Image border (normals undefined) is an edge.
  EXPECT_EQ(cpu[0], 1u);
}

// The device's edge map against geometric_edges_cpu: exact for most pixels; a value within float
// rounding of a threshold may flip (FMA). Returns the edge pixels.
std::size_t expect_edges_match(gpu::Context& ctx, const std::vector<glm::vec4>& v, const std::vector<glm::vec4>& n,
                               ImageSize size) {
  TypedBuffer<glm::vec4> vb(ctx, v.size(), "vertices"), nb(ctx, n.size(), "normals");
  TypedBuffer<std::uint32_t> edges(ctx, v.size(), "edges");
  vb.upload(v);
  nb.upload(n);
  const auto cpu = geometric_edges_cpu(v, n, size, {});
  std::size_t on = 0;
  for (const std::uint32_t c : cpu) on += c;
  for (const bool texels : {true, false}) {  // both variants: texel views, storage buffers
    SCOPED_TRACE(texels ? "texel reads" : "storage reads");
    edges.poison();
    GeometricEdges kernel(ctx, texels);
    test::run_once(ctx, [&](auto& s) { kernel.record(s, vb, nb, edges, size, {}); });
    const auto gpu = edges.download();
    std::size_t differ = 0;
    for (std::size_t i = 0; i < gpu.size(); ++i) {
      differ += gpu[i] != cpu[i];
      EXPECT_LE(gpu[i], 1u) << "unwritten or invalid output at " << i;
      if (gpu[i] > 1u) break;
    }
    EXPECT_LE(differ, gpu.size() / 1000) << differ << " pixels differ";
  }
  return on;
}

TEST_F(GpuTest, GeometricEdgesMatchReferenceOnRandomSurfaces) {
  const ImageSize size{127, 61};  // not a multiple of the kernel's 4 pixels per invocation
  const glm::vec4 k{120.0f, 120.0f, 60.0f, 31.0f};
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> d(size.pixels());
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x)
      d[std::size_t{y} * size.width + x] = u(rng) < 0.05f ? 0.0f : 1.5f + 0.3f * std::sin(0.2f * x) * std::cos(0.15f * y) + 0.01f * u(rng);
  const auto v = slam::vertex_map_cpu(d, size, k);
  const auto n = slam::normal_map_cpu(v, size);
  const std::size_t on = expect_edges_match(ctx(), v, n, size);
  EXPECT_GT(on, size.pixels() / 20);      // holes and curvature make edges
  EXPECT_LT(on, size.pixels() * 9 / 10);  // but not everywhere
}

// A real Kinect frame (TUM fr1, 640x480): sensor noise, holes and real object boundaries.
TEST_F(GpuTest, GeometricEdgesMatchReferenceOnARealFrame) {
  SEMAP_NEEDS_DATA("tum-pairs/pair1");
  const cv::Mat raw = cv::imread((test::data_dir() / "tum-pairs" / "pair1" / "dep_curr.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(raw.empty());
  const ImageSize size{std::uint32_t(raw.cols), std::uint32_t(raw.rows)};
  std::vector<float> d(size.pixels());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = raw.at<std::uint16_t>(int(i)) / 5000.0f;
  const auto v = slam::vertex_map_cpu(d, size, {525.0f, 525.0f, 319.5f, 239.5f});
  const auto n = slam::normal_map_cpu(v, size);
  const std::size_t on = expect_edges_match(ctx(), v, n, size);
  EXPECT_GT(on, size.pixels() / 20);
  EXPECT_LT(on, size.pixels() * 9 / 10);
}

TEST(Median9, EqualsTheMiddleOfTheSortedNine) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20000; ++trial) {
    std::array<std::uint32_t, 9> a;
    for (auto& x : a) x = rng() % (trial % 2 ? 4 : 14);
    const auto m = shader::median9(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8]);
    std::nth_element(a.begin(), a.begin() + 4, a.end());
    ASSERT_EQ(m, a[4]);
  }
}

std::vector<std::uint32_t> random_classes(ImageSize cells, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::uint32_t> c(cells.pixels());
  // Blobs of classes with isolated noise cells.
  for (std::uint32_t y = 0; y < cells.height; ++y)
    for (std::uint32_t x = 0; x < cells.width; ++x)
      c[std::size_t{y} * cells.width + x] = (rng() % 10 == 0) ? rng() % 14 : (x / 5 + 3 * (y / 4)) % 14;
  return c;
}

// Random probabilities (N × cells, channel-major), each cell's summing to 1.
std::vector<float> random_probabilities(ImageSize cells, std::uint32_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> p(std::size_t{n} * cells.pixels());
  for (std::size_t i = 0; i < cells.pixels(); ++i) {
    // Peaked at a random class half of the time, so both sides of the threshold occur.
    const std::uint32_t peak = rng() % n;
    float sum = 0;
    for (std::uint32_t c = 0; c < n; ++c) sum += p[c * cells.pixels() + i] = u(rng) + (c == peak && rng() % 2 ? 8.0f : 0.0f);
    for (std::uint32_t c = 0; c < n; ++c) p[c * cells.pixels() + i] /= sum;
  }
  return p;
}

TEST_F(GpuTest, SemanticEdgesMatchReference) {
  constexpr std::uint32_t n = 14;
  for (const ImageSize cells : {ImageSize{13, 7}, ImageSize{40, 30}}) {
    const ImageSize size{cells.width * 8, cells.height * 8};
    const auto classes = random_classes(cells, cells.width);
    const auto prob = random_probabilities(cells, n, cells.height);
    std::mt19937 rng(3);
    std::vector<std::uint32_t> geometric(size.pixels());
    for (auto& g : geometric) g = rng() % 7 == 0;
    TypedBuffer<std::uint32_t> gb(ctx(), size.pixels(), "geometric"), cb(ctx(), cells.pixels(), "classes"),
        fb(ctx(), cells.pixels(), "filtered"), eb(ctx(), size.pixels(), "edges");
    TypedBuffer<float> pb(ctx(), prob.size(), "probabilities");
    gb.upload(geometric);
    cb.upload(classes);
    pb.upload(prob);
    for (const bool texel_reads : {true, false})
    for (const bool semantic : {true, false})
      for (const float confidence : {0.0f, 0.5f}) {
        SCOPED_TRACE(texel_reads ? "texel reads" : "storage reads");
        const SemanticEdges k(ctx(), texel_reads);
        EXPECT_EQ(k.reads_texels(size), texel_reads);  // lavapipe's views span these maps
        fb.poison();
        eb.poison();
        test::run_once(ctx(), [&](auto& s) {
          k.record(s, gb, cb, pb, fb, eb, size, cells, n, {.use_semantic = semantic, .min_confidence = confidence});
        });
        const auto filtered = class_median_cpu(classes, prob, cells, n, confidence);
        if (confidence > 0) {  // both kinds of cells occur
          const auto unsure = std::count_if(filtered.begin(), filtered.end(), [](std::uint32_t c) { return c & kUnsureBit; });
          EXPECT_GT(unsure, 0);
          EXPECT_LT(unsure, std::ptrdiff_t(filtered.size()));
        }
        EXPECT_TRUE(test::all_equal<std::uint32_t>(fb.download(), filtered));
        EXPECT_TRUE(
            test::all_equal<std::uint32_t>(eb.download(), semantic_edges_cpu(geometric, filtered, size, cells, semantic)));
      }
  }
}

TEST(SemanticEdgeRule, TwoUnsureCellsDrawNoEdge) {
  // Four cells of classes 1 | 2 | 3 | 4: cells 1 and 2 are unsure. Their shared side draws no
  // edge; the sides they share with sure cells 0 and 3 do. With the threshold at 0 (eq. 4 as
  // written) all three edges are there.
  const ImageSize cells{4, 1}, size{32, 8};
  const std::vector<std::uint32_t> classes = {1, 2, 3, 4};
  std::vector<float> prob(5 * 4, 0.0f);
  prob[1 * 4 + 0] = 0.9f;  // cell 0: class 1 at 0.9
  prob[2 * 4 + 1] = 0.4f;  // cell 1: class 2 at 0.4 only
  prob[3 * 4 + 2] = 0.5f;  // cell 2: class 3 at 0.5 only
  prob[4 * 4 + 3] = 0.8f;  // cell 3: class 4 at 0.8
  const std::vector<std::uint32_t> geometric(size.pixels(), 0);
  // The 3×3 median of a 1-row strip with replicated borders keeps each cell's class.
  const auto marked = class_median_cpu(classes, prob, cells, 5, 0.6f);
  EXPECT_EQ(marked, (std::vector<std::uint32_t>{1, 2 | kUnsureBit, 3 | kUnsureBit, 4}));
  const auto gated = semantic_edges_cpu(geometric, marked, size, cells);
  for (std::uint32_t x = 0; x < size.width; ++x) EXPECT_EQ(gated[x], (x == 7 || x == 23) ? 1u : 0u) << x;
  const auto plain = semantic_edges_cpu(geometric, class_median_cpu(classes, prob, cells, 5, 0.0f), size, cells);
  for (std::uint32_t x = 0; x < size.width; ++x) EXPECT_EQ(plain[x], (x == 7 || x == 15 || x == 23) ? 1u : 0u) << x;
}

TEST(SemanticEdgeRule, FollowsEquationFour) {
  // Two cells: class 1 | class 2 side by side, 8-pixel cells: only column 7 is an edge.
  const ImageSize cells{2, 1}, size{16, 8};
  const std::vector<std::uint32_t> filtered = {1, 2};
  const std::vector<std::uint32_t> geometric(size.pixels(), 0);
  const auto b = semantic_edges_cpu(geometric, filtered, size, cells);
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) EXPECT_EQ(b[y * size.width + x], x == 7 ? 1u : 0u) << x << "," << y;
  EXPECT_THROW(semantic_edges_cpu(geometric, filtered, {15, 8}, cells), std::invalid_argument);
}

}  // namespace
}  // namespace semap::segment
