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

// Surfels in front of a camera at random pixels, some hidden behind others (beyond the depth
// tolerance of the rendered depth), with random
// labels and confidences; frame labels random with holes. Three frames of label writes must
// match the CPU reference exactly, and the histogram must count every labelled surfel.
TEST_F(GpuTest, LabelWriteAndHistogramMatchReference) {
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
  LabelWrite k_write(ctx(), 5);
  const glm::mat4 identity(1.0f);
  gpu::CommandStream s(ctx());
  for (int frame = 0; frame < 3; ++frame) {
    std::vector<std::uint32_t> labels(depth.size());
    for (auto& l : labels) l = rng() % 4 == 0 ? 0xFFFFFFFFu : (rng() % 2 ? 3u : rng() % (capacity + 5));
    fl.upload(labels);
    s.begin();
    k_write.record_write(s, sb, count, db, fl, identity, k, size, capacity);
    k_write.record_histogram(s, sb, count, holders, capacity);
    s.submit();
    s.wait();
    label_write_cpu(surfels, depth, labels, identity, k, size, capacity, 5);
    const auto gpu = sb.download();
    for (std::uint32_t i = 0; i < count; ++i) {
      ASSERT_EQ(gpu[i].label_created.x, surfels[i].label_created.x) << "surfel " << i << " frame " << frame;
      ASSERT_EQ(gpu[i].label_created.z, surfels[i].label_created.z) << "surfel " << i << " frame " << frame;
      ASSERT_EQ(gpu[i].pos_conf, surfels[i].pos_conf);  // geometry untouched
    }
    EXPECT_TRUE(test::all_equal<std::uint32_t>(holders.download(), label_histogram_cpu(surfels, capacity)));
  }
  // After repeated observation of label 3, many surfels hold it.
  EXPECT_GT(label_histogram_cpu(surfels, capacity)[3], count / 4);
}

}  // namespace
}  // namespace semap::segment
