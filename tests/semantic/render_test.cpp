#include "base/classes.hpp"
#include "semantic/semantic_render.hpp"
#include "semantic/surfel_fusion.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"

#include <bit>
#include <cmath>
#include <random>

namespace semap::shader {
#include "common/camera.glsl"
#include "common/label.glsl"
}

namespace semap::semantic {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

constexpr std::uint32_t kClasses = class_count;

TEST_F(GpuTest, LabelAndClassMapsMatchReference) {
  const ImageSize size{104, 56};
  const std::uint32_t surfel_count = 700, capacity = 40;
  std::mt19937 rng(17);
  std::vector<shader::Surfel> surfels(surfel_count);
  for (auto& s : surfels) {
    s = {};
    const std::uint32_t l = rng() % (capacity + 10);  // some beyond the table: no label
    s.label_created.x = rng() % 5 == 0 ? 0u : shader::surfel_label_encode(l);
  }
  std::vector<std::uint32_t> index(size.pixels()), resolve(capacity);
  for (auto& i : index) i = rng() % 4 == 0 ? 0xFFFFFFFFu : rng() % surfel_count;
  for (std::uint32_t l = 0; l < capacity; ++l) resolve[l] = rng() % 3 == 0 ? rng() % (l + 1) : l;  // merges
  std::vector<float> P(capacity * kClasses), gamma(capacity);
  for (auto& p : P) p = static_cast<float>(rng() % 1000) / 1000.0f;
  for (auto& g : gamma) g = rng() % 4 == 0 ? 0.0f : 1.5f;

  TypedBuffer<shader::Surfel> sb(ctx(), surfel_count, "surfels");
  TypedBuffer<std::uint32_t> ib(ctx(), index.size(), "index"), rb(ctx(), capacity, "resolve"),
      lb(ctx(), index.size(), "label map"), cb(ctx(), index.size(), "classes");
  TypedBuffer<float> pb(ctx(), index.size(), "class prob");
  LabelProbabilities table(ctx(), capacity, kClasses);
  sb.upload(surfels);
  ib.upload(index);
  rb.upload(resolve);
  table.probabilities().upload(P);
  table.confidence().upload(gamma);
  const auto L = label_map_cpu(index, surfels, resolve);
  const auto [cls, prob] = class_map_cpu(L, P, gamma, kClasses);
  for (const bool texels : {true, false}) {  // label_map's two variants: texel views, storage buffers
    SCOPED_TRACE(texels ? "texel reads" : "storage reads");
    lb.poison();
    cb.poison();
    pb.poison();
    SemanticRender render(ctx(), texels);
    gpu::CommandStream s(ctx());
    s.begin();
    render.record_label_map(s, ib, sb, rb, lb, size, capacity);
    render.record_class_map(s, lb, table, cb, pb, size);
    s.submit();
    s.wait();
    // lavapipe's texel views span these buffers, so the variant asked for is the one dispatched.
    EXPECT_EQ(render.last_label_map_kernel(), texels ? "semantic/label_map_texels" : "semantic/label_map");
    EXPECT_TRUE(test::all_equal<std::uint32_t>(lb.download(), L));
    EXPECT_TRUE(test::all_equal<std::uint32_t>(cb.download(), cls));
    EXPECT_TRUE(test::all_close(pb.download(), prob, 0.0f));
  }
  std::size_t labelled = 0;
  for (auto l : L) labelled += l != kNoLabel;
  EXPECT_GT(labelled, L.size() / 3);
}

TEST_F(GpuTest, PerSurfelBaselineMatchesReferenceAndSkipsHiddenSurfels) {
  const ImageSize size{64, 48};
  const glm::vec4 k{60.0f, 60.0f, 31.5f, 23.5f};
  std::vector<shader::Surfel> surfels;
  std::vector<std::uint32_t> index(size.pixels(), 0xFFFFFFFFu);  // the front surfel per pixel
  std::vector<std::uint32_t> depth(size.pixels(), 0xFFFFFFFFu);  // its depth: the rendered depth
  std::mt19937 rng(2);
  // One surfel at most pixels; every 7th pixel also has a hidden one behind it.
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      if (rng() % 6 == 0) continue;
      const float z = 1.0f + 0.01f * static_cast<float>(rng() % 100);
      shader::Surfel s{};
      s.pos_conf = glm::vec4(shader::back_project(k, float(x), float(y), z), 1.0f);
      index[std::size_t{y} * size.width + x] = static_cast<std::uint32_t>(surfels.size());
      depth[std::size_t{y} * size.width + x] = std::bit_cast<std::uint32_t>(s.pos_conf.z);
      surfels.push_back(s);
      if ((y * size.width + x) % 7 == 0) {
        s.pos_conf = glm::vec4(shader::back_project(k, float(x), float(y), z + 0.5f), 1.0f);
        surfels.push_back(s);
      }
    }
  const auto count = static_cast<std::uint32_t>(surfels.size());
  TypedBuffer<shader::Surfel> sb(ctx(), count, "surfels");
  TypedBuffer<std::uint32_t> db(ctx(), depth.size(), "depth");
  TypedBuffer<float> prob(ctx(), 8 * 6 * kClasses, "prob");
  sb.upload(surfels);
  db.upload(depth);
  SurfelFusion fusion(ctx(), count + 100, kClasses);
  std::vector<float> expected(std::size_t{count + 100} * kClasses, 0.0f);
  std::vector<std::uint32_t> stamps(count + 100, 0);
  gpu::CommandStream s(ctx());
  const glm::mat4 identity(1.0f);
  for (int frame = 0; frame < 3; ++frame) {
    const auto p = test::random_distributions(kClasses, 8 * 6, 40 + frame);
    prob.upload(p);
    s.begin();
    fusion.record_update(s, sb, count, db, prob, identity, k, size);
    s.submit();
    s.wait();
    surfel_fusion_cpu(surfels, depth, p, identity, k, size, 8, kClasses, expected, stamps);
  }
  const auto got = fusion.probabilities().download();
  EXPECT_TRUE(test::all_close(got, expected, 1e-6f, 1e-4f));
  EXPECT_TRUE(test::all_equal<std::uint32_t>(fusion.stamps().download(), stamps));
  // Hidden surfels were never updated; visible ones hold a distribution.
  std::size_t hidden = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    float z = 0;
    for (std::uint32_t c = 0; c < kClasses; ++c) z += got[i * kClasses + c];
    const bool visible = std::find(index.begin(), index.end(), i) != index.end();
    if (!visible) ++hidden;
    EXPECT_EQ(stamps[i], visible ? 1u : 0u) << i;  // created at frame 0: stamp 1 once observed
    if (visible) {
      EXPECT_NEAR(z, 1.0f, 1e-4f) << i;
    }
  }
  EXPECT_GT(hidden, 10u);
  EXPECT_EQ(fusion.bytes_for(count), std::size_t{count} * kClasses * 4);
}

}  // namespace
}  // namespace semap::semantic
