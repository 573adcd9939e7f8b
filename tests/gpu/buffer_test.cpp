#include "gpu/buffer.hpp"
#include "options/environment.hpp"
#include "support/gpu_fixture.hpp"

#include <gmock/gmock.h>

#include <cmath>
#include <numeric>

namespace semap::gpu {
namespace {

using test::GpuTest;

TEST_F(GpuTest, BufferRoundTripsData) {
  TypedBuffer<int> b(ctx(), 1001, "roundtrip");
  std::vector<int> in(1001);
  std::iota(in.begin(), in.end(), -500);
  b.upload(in);
  EXPECT_EQ(b.download(), in);
  const std::vector<int> part = {7, 8, 9};
  b.upload(part, 998);
  const auto out = b.download();
  EXPECT_EQ(out[997], 497);
  EXPECT_EQ(out[998], 7);
  EXPECT_EQ(out[1000], 9);
}

TEST_F(GpuTest, OutOfBoundsAccessIsAnErrorNamingTheBuffer) {
  TypedBuffer<float> b(ctx(), 10, "small");
  std::vector<float> eleven(11);
  try {
    b.upload(eleven);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'small'"));
  }
  std::vector<float> two(2);
  EXPECT_THROW(b.upload(two, 9), std::out_of_range);
  EXPECT_THROW(b.download(two, 9), std::out_of_range);
  EXPECT_NO_THROW(b.upload(two, 8));
}

TEST_F(GpuTest, EmptyBufferIsRejected) { EXPECT_THROW(Buffer(ctx(), 0, "empty"), std::invalid_argument); }

TEST_F(GpuTest, PoisonSetsEveryByte) {
  TypedBuffer<std::uint32_t> b(ctx(), 33, "poisoned");
  b.poison();
  for (auto v : b.download()) EXPECT_EQ(v, 0xFFFFFFFFu);
}

TEST_F(GpuTest, AllocationsAreCounted) {
  const auto before = ctx().allocated_bytes();
  {
    Buffer b(ctx(), 1 << 20, "counted");
    EXPECT_GE(ctx().allocated_bytes(), before + (1 << 20));
  }
  EXPECT_EQ(ctx().allocated_bytes(), before);
}

// The staging path (discrete GPUs without host-visible device memory), forced on any device.
TEST(BufferStaging, RoundTripsAndPoisonsThroughStagingCopies) {
  ContextConfig config = cli::default_context_config();
  config.validation = config.synchronization_validation = true;
  config.force_staging = true;
  Context staged(config);
  TypedBuffer<float> b(staged, 777, "staged");
  EXPECT_FALSE(b.raw().host_mapped());
  std::vector<float> in(777);
  std::iota(in.begin(), in.end(), 0.5f);
  b.upload(in);
  EXPECT_EQ(b.download(), in);
  std::vector<float> part(3, -1.0f), back(3);
  b.upload(part, 500);
  b.download(back, 499);
  EXPECT_EQ(back[0], 499.5f);
  EXPECT_EQ(back[1], -1.0f);
  b.poison();
  for (float v : b.download()) EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(staged.validation_messages().empty()) << staged.validation_messages().front();
}

}  // namespace
}  // namespace semap::gpu
