#include "segment/label_write.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"

#include <bit>
#include <random>

namespace semap::shader {
#include "common/camera.glsl"
#include "common/label.glsl"
}

namespace semap::segment {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

// Each test runs both ways of reading the surfels, depth and labels: texel views and storage buffers.
class LabelWriteTest : public GpuTest, public ::testing::WithParamInterface<bool> {};

// Surfels in front of a camera at random pixels, some hidden behind others (beyond the depth
// tolerance of the rendered depth), with random
// labels and confidences; frame labels random with holes. Three frames of label writes must
// match the CPU reference exactly, and the histogram must count every labelled surfel, the
// surfels of merged-away labels moved to the labels they merged into.
TEST_P(LabelWriteTest, LabelWriteAndHistogramMatchReference) {
  const ImageSize size{61, 37};
  const glm::vec4 k{50.0f, 50.0f, 30.0f, 18.0f};
  const std::uint32_t capacity = 20;
  std::mt19937 rng(4);
  std::vector<shader::Surfel> surfels;
  std::vector<std::uint32_t> depth(size.pixels(), 0xFFFFFFFFu);  // rendered closest depth, float bits
  for (std::uint32_t i = 0; i < size.pixels(); ++i) {
    if (rng() % 5 == 0) continue;
    shader::Surfel s{};
    s.pos_conf = glm::vec4(shader::back_project(k, float(i % size.width), float(i / size.width), 2.0f), 1.0f);
    s.label_created.x = rng() % 3 == 0 ? 0u : shader::surfel_label_encode(rng() % capacity);
    s.label_created.z = rng() % 4;
    depth[i] = std::bit_cast<std::uint32_t>(2.0f);
    surfels.push_back(s);
    if (rng() % 6 == 0) {  // a hidden surfel behind, never the pixel's winner
      s.pos_conf.z += 0.5f;
      surfels.push_back(s);
    }
  }
  const auto count = static_cast<std::uint32_t>(surfels.size());
  TypedBuffer<shader::Surfel> sb(ctx(), count, "surfels");
  TypedBuffer<std::uint32_t> db(ctx(), depth.size(), "depth"), fl(ctx(), depth.size(), "frame labels"),
      holders(ctx(), capacity, "holders");
  sb.upload(surfels);
  db.upload(depth);
  holders.poison();
  LabelWrite k_write(ctx(), 5, {}, GetParam());
  const glm::mat4 identity(1.0f);
  // Labels 5, 6 and 7 were merged into 2 (7 through 6), 9 into 0; 15 is not in use.
  std::vector<std::uint32_t> resolve(capacity);
  for (std::uint32_t l = 0; l < capacity; ++l) resolve[l] = l;
  resolve[5] = resolve[6] = resolve[7] = 2, resolve[9] = 0, resolve[15] = 0xFFFFFFFFu;
  TypedBuffer<std::uint32_t> rb(ctx(), capacity, "resolve");
  rb.upload(resolve);
  gpu::CommandStream s(ctx());
  for (int frame = 0; frame < 3; ++frame) {
    std::vector<std::uint32_t> labels(depth.size());
    for (auto& l : labels) l = rng() % 4 == 0 ? 0xFFFFFFFFu : (rng() % 2 ? 3u : rng() % (capacity + 5));
    fl.upload(labels);
    s.begin();
    k_write.record_write(s, sb, count, db, fl, identity, k, size, capacity);
    k_write.record_histogram(s, sb, count, rb, holders, capacity);
    s.submit();
    // lavapipe's texel views span these buffers, so the variant asked for is the one dispatched.
    EXPECT_EQ(k_write.last_write_kernel(), GetParam() ? "segment/label_write_texels" : "segment/label_write");
    s.wait();
    label_write_cpu(surfels, depth, labels, identity, k, size, capacity, 5);
    const auto expected_holders = label_histogram_cpu(surfels, resolve, capacity);
    const auto gpu = sb.download();
    for (std::uint32_t i = 0; i < count; ++i) {
      ASSERT_EQ(gpu[i].label_created.x, surfels[i].label_created.x) << "surfel " << i << " frame " << frame;
      ASSERT_EQ(gpu[i].label_created.z, surfels[i].label_created.z) << "surfel " << i << " frame " << frame;
      ASSERT_EQ(gpu[i].pos_conf, surfels[i].pos_conf);  // geometry untouched
    }
    EXPECT_TRUE(test::all_equal<std::uint32_t>(holders.download(), expected_holders));
    // No surfel holds a merged-away label after the pass.
    for (const std::uint32_t merged : {5u, 6u, 7u, 9u}) EXPECT_EQ(expected_holders[merged], 0u) << merged;
  }
  // After repeated observation of label 3, many surfels hold it; merged-away labels were moved.
  const auto final_holders = label_histogram_cpu(surfels, resolve, capacity);
  EXPECT_GT(final_holders[3], count / 4);
  EXPECT_GT(final_holders[2], 0u);
}

// A surfel on an unlabelled (edge) pixel borrows the nearest labelled pixel of its own surface:
// only when it holds no label, never from a pixel of another surface, never beyond the radius.
TEST_P(LabelWriteTest, UnlabelledSurfelsOnEdgePixelsBorrowTheNearestLabelOfTheirSurface) {
  const ImageSize size{16, 8};
  const glm::vec4 k{20.0f, 20.0f, 7.5f, 3.5f};
  const std::uint32_t capacity = 10, none = 0xFFFFFFFFu;
  std::vector<std::uint32_t> depth(size.pixels()), labels(size.pixels(), none);
  for (std::uint32_t i = 0; i < size.pixels(); ++i) depth[i] = std::bit_cast<std::uint32_t>(i % size.width < 8 ? 2.0f : 3.0f);
  auto at = [&](int x, int y) { return std::size_t(y) * size.width + x; };
  labels[at(2, 4)] = 4;   // two pixels left of surfel A, same surface
  labels[at(5, 3)] = 6;   // one pixel from A: the nearest
  labels[at(9, 6)] = 7;   // the far surface, two pixels from surfel C, which lies on the near one
  auto surfel_at = [&](int x, int y, float z, std::uint32_t label, std::uint32_t conf) {
    shader::Surfel s{};
    s.pos_conf = glm::vec4(shader::back_project(k, float(x), float(y), z), 1.0f);
    s.label_created.x = shader::surfel_label_encode(label);
    s.label_created.z = conf;
    return s;
  };
  std::vector<shader::Surfel> surfels = {
      surfel_at(4, 3, 2.0f, none, 0),  // A: borrows 6 (distance 1) over 4 (distance 2.2)
      surfel_at(4, 4, 2.0f, 2, 3),     // B: holds a label: keeps it
      surfel_at(7, 6, 2.0f, none, 0),  // C: (9, 6) is two pixels away but 1 m behind: nothing to borrow
      surfel_at(13, 6, 3.0f, none, 0), // D: no labelled pixel within the radius
  };
  std::vector<shader::Surfel> expected = surfels;
  label_write_cpu(expected, depth, labels, glm::mat4(1.0f), k, size, capacity, 5);
  EXPECT_EQ(shader::surfel_label_decode(expected[0].label_created.x), 6u);
  EXPECT_EQ(expected[0].label_created.z, 1u);
  EXPECT_EQ(shader::surfel_label_decode(expected[1].label_created.x), 2u);
  EXPECT_EQ(expected[1].label_created.z, 3u);
  EXPECT_EQ(shader::surfel_label_decode(expected[2].label_created.x), none);
  EXPECT_EQ(shader::surfel_label_decode(expected[3].label_created.x), none);

  TypedBuffer<shader::Surfel> sb(ctx(), surfels.size(), "surfels");
  TypedBuffer<std::uint32_t> db(ctx(), depth.size(), "depth"), fl(ctx(), labels.size(), "frame labels");
  sb.upload(surfels);
  db.upload(depth);
  fl.upload(labels);
  LabelWrite k_write(ctx(), 5, {}, GetParam());
  test::run_once(ctx(), [&](auto& s) {
    k_write.record_write(s, sb, std::uint32_t(surfels.size()), db, fl, glm::mat4(1.0f), k, size, capacity);
  });
  const auto gpu = sb.download();
  for (std::size_t i = 0; i < surfels.size(); ++i) {
    EXPECT_EQ(gpu[i].label_created.x, expected[i].label_created.x) << i;
    EXPECT_EQ(gpu[i].label_created.z, expected[i].label_created.z) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Reads, LabelWriteTest, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "Texels" : "Storage"; });

}  // namespace
}  // namespace semap::segment
