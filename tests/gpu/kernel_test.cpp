#include "gpu/embedded_spirv.hpp"
#include "gpu/kernel.hpp"
#include "gpu/reduce.hpp"
#include "support/gpu_fixture.hpp"

#include <gmock/gmock.h>

#include <random>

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

// A uniform texel buffer binding: reflected as one, bound through a view of the named format
// at an offset, read exactly (every word of a poisoned output written), and refused by name
// when bound without a format or given a format where the kernel has a storage buffer; bound by
// gpu::reads_rows to either variant.
TEST_F(GpuTest, TexelBufferBindingReadsThroughAView) {
  const auto iface = reflect(embedded::spirv("gpu/copy_texels"), "gpu/copy_texels");
  ASSERT_EQ(iface.bindings, 2u);
  EXPECT_TRUE(iface.texel[0]);
  EXPECT_FALSE(iface.texel[1]);
  EXPECT_FALSE(reflect(embedded::spirv("gpu/copy"), "gpu/copy").texel[0]);

  TypedKernel<CopyPush> copy(ctx(), kernels::gpu_copy_texels, linear_workgroup(ctx()));
  TypedKernel<CopyPush> plain(ctx(), kernels::gpu_copy, linear_workgroup(ctx()));
  ASSERT_TRUE(copy.texel_binding(0));
  const std::size_t align = std::max<std::size_t>(16, ctx().limits().minTexelBufferOffsetAlignment);
  const std::size_t offset_words = align / 4, count = 1000;  // uvec4s copied
  std::vector<std::uint32_t> data(offset_words + count * 4 + 8);
  std::mt19937 rng(5);
  for (auto& w : data) w = static_cast<std::uint32_t>(rng());
  TypedBuffer<std::uint32_t> src(ctx(), data.size(), "texel source"), dst(ctx(), count * 4 + 4, "texel copy");
  src.upload(data);
  dst.raw().fill_bytes(0xA5);
  const auto groups = copy.groups_for(count);
  for (int round = 0; round < 2; ++round) {  // the second dispatch reuses the buffer's view
    CommandStream s(ctx());
    s.begin();
    s.dispatch(copy, {reads_texels(src, VK_FORMAT_R32G32B32A32_UINT, offset_words * 4, count * 16), writes(dst)},
               CopyPush{std::uint32_t(count)}, groups);
    s.submit();
    s.wait();
  }
  const auto got = dst.download();
  for (std::size_t i = 0; i < count * 4; ++i) ASSERT_EQ(got[i], data[offset_words + i]) << "word " << i;
  for (std::size_t i = count * 4; i < got.size(); ++i) EXPECT_EQ(got[i], 0xA5A5A5A5u) << "word " << i << " past the copy";

  // gpu::reads_rows binds the same range either way: as texels to the texel variant, as a
  // storage buffer to the plain one (the variant a device with small texel views gets).
  EXPECT_TRUE(texels_fit(ctx(), VK_FORMAT_R32G32B32A32_UINT, count * 16));
  EXPECT_FALSE(texels_fit(ctx(), VK_FORMAT_R32_UINT, (std::size_t{ctx().limits().maxTexelBufferElements} + 1) * 4));
  for (TypedKernel<CopyPush>* k : {&copy, &plain}) {
    dst.raw().fill_bytes(0xA5);
    CommandStream s(ctx());
    s.begin();
    s.dispatch(*k, {reads_rows(src, VK_FORMAT_R32G32B32A32_UINT, offset_words * 4, count * 16), writes(dst)},
               CopyPush{std::uint32_t(count)}, groups);
    s.submit();
    s.wait();
    const auto rows = dst.download();
    for (std::size_t i = 0; i < count * 4; ++i) ASSERT_EQ(rows[i], data[offset_words + i]) << k->name() << " word " << i;
    EXPECT_EQ(rows[count * 4], 0xA5A5A5A5u) << k->name() << " past the copy";
  }

  CommandStream s(ctx());
  s.begin();
  auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message([&] { s.dispatch(copy, {reads(src), writes(dst)}, CopyPush{16}, {1, 1, 1}); })
                .find("is a texel buffer"), std::string::npos);
  EXPECT_NE(message([&] {
              s.dispatch(plain, {reads_texels(src, VK_FORMAT_R32G32B32A32_UINT), writes(dst)}, CopyPush{16}, {1, 1, 1});
            }).find("not a texel buffer"), std::string::npos);
  EXPECT_NE(message([&] {
              s.dispatch(copy, {reads_texels(src, VK_FORMAT_R32G32B32A32_UINT, 0, 20), writes(dst)}, CopyPush{1}, {1, 1, 1});
            }).find("not whole texels"), std::string::npos);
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
