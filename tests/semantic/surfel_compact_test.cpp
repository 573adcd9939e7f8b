// The per-surfel baseline's data follows the map's compaction: slam::SurfelMap's remap (written
// by slam/surfel_cleanup) and semantic/surfel_compact together keep every kept surfel's
// probabilities and stamp with it, and drop the removed ones.
#include "base/classes.hpp"
#include "semantic/surfel_fusion.hpp"
#include "slam/surfel_map.hpp"
#include "support/gpu_fixture.hpp"

#include <map>

namespace semap::semantic {
namespace {

using test::GpuTest;

TEST_F(GpuTest, PerSurfelProbabilitiesFollowTheMapCompaction) {
  constexpr std::uint32_t kClasses = class_count, kCount = 777;
  slam::SurfelMapConfig config;
  config.capacity = 1000;
  config.stable_conf = 10.0f;
  config.max_unseen = 30;
  slam::SurfelMap map(ctx(), {64, 48}, glm::vec4(50.0f, 50.0f, 32.0f, 24.0f), config);
  // Every third surfel is unstable and unseen for 50 frames: removed at frame 100.
  std::vector<slam::Surfel> surfels(kCount);
  for (std::uint32_t i = 0; i < kCount; ++i) {
    surfels[i] = {};
    surfels[i].pos_conf = glm::vec4(float(i), 0.0f, 2.0f, i % 3 == 0 ? 1.0f : 20.0f);
    surfels[i].color_time = glm::vec4(0.5f, 0.5f, 0.5f, i % 3 == 0 ? 50.0f : 99.0f);
    surfels[i].label_created.y = i % 17;  // creation frame
  }
  map.upload(surfels);
  SurfelFusion fusion(ctx(), config.capacity, kClasses);
  std::vector<float> prob(std::size_t{config.capacity} * kClasses, 0.0f);
  std::vector<std::uint32_t> stamps(config.capacity, 0);
  for (std::uint32_t i = 0; i < kCount; ++i) {
    for (std::uint32_t c = 0; c < kClasses; ++c) prob[i * kClasses + c] = float(i) + 0.01f * float(c);
    stamps[i] = surfels[i].label_created.y + 1;
  }
  fusion.probabilities().upload(prob);
  fusion.stamps().upload(stamps);

  gpu::CommandStream s(ctx());
  s.begin();
  map.record_cleanup(s, 100);
  fusion.record_compact(s, map.remap(), map.remap_count());
  s.submit();
  s.wait();
  map.sync();
  const auto kept = map.download();
  ASSERT_EQ(kept.size(), kCount - (kCount + 2) / 3);
  const auto got = fusion.probabilities().download();
  const auto got_stamps = fusion.stamps().download();
  std::map<std::uint32_t, bool> seen;
  for (std::uint32_t j = 0; j < kept.size(); ++j) {
    const auto i = static_cast<std::uint32_t>(kept[j].pos_conf.x);  // the surfel's old index
    ASSERT_NE(i % 3, 0u) << "a removed surfel was kept";
    ASSERT_FALSE(seen[i]) << "surfel " << i << " kept twice";
    seen[i] = true;
    for (std::uint32_t c = 0; c < kClasses; ++c)
      ASSERT_EQ(got[j * kClasses + c], float(i) + 0.01f * float(c)) << "slot " << j << " class " << c;
    ASSERT_EQ(got_stamps[j], surfels[i].label_created.y + 1);
  }
  // The remap itself: kept ids point at their new slot, removed ones at nothing.
  std::vector<std::uint32_t> r(map.remap_count());
  map.remap().read(std::as_writable_bytes(std::span<std::uint32_t>(r)));
  for (std::uint32_t i = 0; i < kCount; ++i) {
    if (i % 3 == 0) {
      EXPECT_EQ(r[i], 0xFFFFFFFFu);
    } else {
      ASSERT_LT(r[i], kept.size());
      EXPECT_EQ(static_cast<std::uint32_t>(kept[r[i]].pos_conf.x), i);
    }
  }
}

}  // namespace
}  // namespace semap::semantic
