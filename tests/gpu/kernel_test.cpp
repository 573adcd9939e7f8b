#include "gpu/embedded_spirv.hpp"
#include "gpu/kernel.hpp"
#include "gpu/reduce.hpp"
#include "support/gpu_fixture.hpp"

#include <gmock/gmock.h>

namespace semap::gpu {
namespace {

using ::testing::HasSubstr;
using test::GpuTest;

struct CopyPush {
  std::uint32_t count;
};

TEST(EmbeddedSpirv, EveryShaderIsEmbeddedAndValidSpirv) {
  ASSERT_FALSE(embedded::all_kernels().empty());
  for (const auto& k : embedded::all_kernels()) {
    ASSERT_GT(k.word_count, 5u) << k.name;
    EXPECT_EQ(k.words[0], 0x07230203u) << k.name;
  }
  EXPECT_NO_THROW(embedded::spirv("slam/vertex_map"));
}

TEST(EmbeddedSpirv, UnknownKernelNamesItAndItsStage) {
  try {
    embedded::spirv("slam/no_such_kernel");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("slam/no_such_kernel"));
    EXPECT_THAT(e.what(), HasSubstr("slam/vertex_map"));
  }
}

TEST(Reflect, ReadsBindingsPushConstantsAndSpecIds) {
  const auto copy = reflect(embedded::spirv("gpu/copy"), "gpu/copy");
  EXPECT_EQ(copy.bindings, 2u);
  EXPECT_TRUE(copy.has_push_constants);
  const auto reduce = reflect(embedded::spirv("gpu/reduce"), "gpu/reduce");
  EXPECT_THAT(reduce.spec_ids, ::testing::Contains(3u));
  EXPECT_THROW(reflect(std::vector<std::uint32_t>{1, 2, 3, 4, 5, 6}, "junk"), std::runtime_error);
}

TEST_F(GpuTest, PushConstantMismatchIsAnError) {
  EXPECT_THROW(Kernel(ctx(), kernels::gpu_copy, 0, linear_workgroup(ctx())), std::invalid_argument);
  EXPECT_NO_THROW(TypedKernel<CopyPush>(ctx(), kernels::gpu_copy, linear_workgroup(ctx())));
}

// Kernel ids and their constants come from the build's scan of shaders/: the table and the
// SPIR-V agree, and a constant works only on the kernel that declares it.
TEST(KernelIds, GeneratedConstantsMatchTheSpirv) {
  EXPECT_EQ(kernels::slam_icp_reduce.name, "slam/icp_reduce");
  EXPECT_EQ(kernels::slam_icp_reduce.PHOTO_HUBER.id, 3u);
  // id 9 means one thing per kernel: the subgroup size in one, a weight count in the other.
  EXPECT_EQ(kernels::cnn_conv2d_broadcast.SG.id, 9u);
  EXPECT_EQ(kernels::cnn_conv2d_uniform.WEIGHT_VECS.id, 9u);
  for (const auto& k : embedded::all_kernels()) {
    const auto reflected = reflect({k.words, k.word_count}, k.name).spec_ids;
    for (const std::uint32_t id : reflected) {
      if (id >= 3) {
        EXPECT_THAT(k.spec_ids, ::testing::Contains(id)) << k.name;
      }
    }
  }
}

TEST_F(GpuTest, SpecializationConstantsAreCheckedByKernel) {
  EXPECT_NO_THROW(Kernel(ctx(), kernels::gpu_reduce, 16, linear_workgroup(ctx()),
                         SpecConstants().set(kernels::gpu_reduce.K, 1u)));
  try {
    Kernel(ctx(), kernels::gpu_reduce, 16, linear_workgroup(ctx()),
           SpecConstants().set(kernels::semantic_block_fusion.CELL, 8u));
    FAIL() << "another kernel's constant was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("CELL belongs to kernel 'semantic/block_fusion'"));
  }
  EXPECT_THROW(Kernel(ctx(), kernels::gpu_reduce, 16, linear_workgroup(ctx()),
                      SpecConstants().set(kernels::gpu_reduce.K, 1u).set(kernels::gpu_reduce.K, 2u)),
               std::invalid_argument);
}

TEST_F(GpuTest, WorkgroupOverTheDeviceLimitIsAnError) {
  EXPECT_THROW(TypedKernel<CopyPush>(ctx(), kernels::gpu_copy, {ctx().limits().maxComputeWorkGroupInvocations + 1, 1, 1}),
               std::invalid_argument);
}

TEST_F(GpuTest, DispatchChecksBindingCountAndRange) {
  TypedKernel<CopyPush> copy(ctx(), kernels::gpu_copy, linear_workgroup(ctx()));
  TypedBuffer<std::uint32_t> a(ctx(), 64, "a"), b(ctx(), 64, "b");
  CommandStream s(ctx());
  s.begin();
  EXPECT_THROW(s.dispatch(copy, {reads(a)}, CopyPush{16}, {1, 1, 1}), std::invalid_argument);
  EXPECT_THROW(s.dispatch(copy, {reads(a), writes(b, 0, 1024)}, CopyPush{16}, {1, 1, 1}), std::out_of_range);
  s.dispatch(copy, {reads(a), writes(b)}, CopyPush{16}, {1, 1, 1});
  s.submit();
  s.wait();
}

TEST_F(GpuTest, SpecializedWorkgroupSizeIsUsed) {
  // 1000 uvec4 copied by exactly ceil(1000 / 8) groups of 8: a workgroup size other than 8
  // would leave words uncopied (smaller) or is caught by the bounds check (larger).
  TypedKernel<CopyPush> copy(ctx(), kernels::gpu_copy, {8, 1, 1});
  const std::size_t n = 1000;
  TypedBuffer<std::uint32_t> a(ctx(), 4 * n, "a"), b(ctx(), 4 * n, "b");
  std::vector<std::uint32_t> in(4 * n);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = static_cast<std::uint32_t>(i * 2654435761u);
  a.upload(in);
  b.poison();
  CommandStream s(ctx());
  s.begin();
  EXPECT_EQ(copy.groups_for(n)[0], 125u);
  s.dispatch(copy, {reads(a), writes(b)}, CopyPush{static_cast<std::uint32_t>(n)}, copy.groups_for(n));
  s.submit();
  s.wait();
  EXPECT_EQ(b.download(), in);
}

}  // namespace
}  // namespace semap::gpu
