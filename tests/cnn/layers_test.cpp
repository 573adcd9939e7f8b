// Every layer kernel against its CPU reference on random odd shapes, with poisoned outputs,
// over several register blockings (the blocking must never change the result).
#include "cnn/layers.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"

#include <glm/gtc/packing.hpp>

#include <random>

namespace semap::cnn {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

Layer random_layer(LayerOp op, std::uint32_t in_c, std::uint32_t out_c, std::uint32_t k, std::uint32_t stride,
                   std::uint32_t pad, bool relu, std::uint32_t seed) {
  Layer l;
  l.name = "test";
  l.op = op;
  l.kernel = k;
  l.stride = stride;
  l.pad = pad;
  l.relu = relu;
  l.weights = test::random_floats(std::size_t{out_c} * in_c * k * k, -0.5f, 0.5f, seed);
  l.bias = test::random_floats(out_c, -0.5f, 0.5f, seed + 1);
  return l;
}

struct ConvCase {
  std::uint32_t in_c, out_c, k, stride, pad, h, w;
  bool relu, residual;
};

class ConvTest : public GpuTest, public ::testing::WithParamInterface<ConvCase> {};

TEST_P(ConvTest, MatchesCpuForEveryBlocking) {
  const ConvCase c = GetParam();
  const TensorShape in{c.in_c, c.h, c.w};
  const TensorShape out{c.out_c, conv_out_size(c.h, c.k, c.stride, c.pad), conv_out_size(c.w, c.k, c.stride, c.pad)};
  Layer l = random_layer(LayerOp::conv, c.in_c, c.out_c, c.k, c.stride, c.pad, c.relu, 11 + c.k);
  l.inputs = c.residual ? std::vector<int>{0, 1} : std::vector<int>{0};
  const auto x = test::random_floats(in.count(), -1.0f, 1.0f, 5);
  const auto r = test::random_floats(out.count(), -1.0f, 1.0f, 6);
  const auto expected = conv2d_cpu(x, in, l, out, c.residual ? std::span<const float>(r) : std::span<const float>());
  TypedBuffer<float> xb(ctx(), x.size(), "x"), rb(ctx(), r.size(), "r"), yb(ctx(), out.count(), "y");
  xb.upload(x);
  rb.upload(r);
  using enum ConvKernel;
  // The uniform kernel reads its input and weights through texel buffers by default
  // (cnn/conv2d_uniform_texels, vec4 rows wherever a block's row segments are 4-aligned);
  // `texels = false` is its storage path.
  ConvBlocking storage8{uniform, 8, 8, 64}, storage4{uniform, 4, 8, 32};
  storage8.texels = storage4.texels = false;
  std::vector<ConvBlocking> blockings{{direct, 1, 4, 8},   {direct, 4, 8, 64},  {direct, 8, 4, 32},
                                      {direct, 2, 16, 64}, {uniform, 8, 8, 64}, {uniform, 3, 4, 32},
                                      {uniform, 4, 8, 32}, {uniform, 2, 8, 64}, storage8,
                                      storage4,            choose_blocking(ctx(), c.k, c.stride, out, c.in_c)};
  const std::uint32_t sub = ctx().info().subgroup_size;
  if (supports_broadcast(ctx()))
    for (ConvBlocking b : {ConvBlocking{broadcast, 4, 2 * sub, 64}, ConvBlocking{broadcast, 1, sub, sub},
                           ConvBlocking{broadcast, 8, sub, 2 * sub}})
      if (b.workgroup <= ctx().limits().maxComputeWorkGroupInvocations) blockings.push_back(b);
  for (const ConvBlocking& b : blockings) {
    SCOPED_TRACE(::testing::Message() << int(b.kernel) << " pixels " << b.pixels << " channels " << b.channels
                                      << (b.texels ? "" : " storage"));
    Conv2d conv(ctx(), l, in, out, b);
    EXPECT_EQ(conv.texels(), b.kernel == uniform && b.texels);
    if (b.kernel == uniform && b.texels) {
      // The texel variant reads every block's weights from one texel view: one dispatch.
      EXPECT_EQ(conv.dispatches(), 1u);
    } else if (b.kernel == uniform && b.channels == 8) {
      // Blocks of 8 channels bound several to a range: as many as fit 64 KiB (or the device's
      // smaller maxUniformBufferRange), each at an aligned offset.
      const std::size_t align = std::max<std::size_t>(16, ctx().limits().minUniformBufferOffsetAlignment);
      const std::size_t block = (std::size_t{c.in_c} * c.k * c.k * 32 + align - 1) / align * align;
      const std::size_t range = std::min<std::size_t>(65536, ctx().limits().maxUniformBufferRange);
      const std::size_t per_range = std::max<std::size_t>(1, range / block);
      EXPECT_EQ(conv.dispatches(), div_up(div_up(c.out_c, 8), per_range));
    }
    yb.poison();
    test::run_once(ctx(), [&](auto& s) { conv.record(s, whole(xb), whole(yb), whole(rb)); });
    EXPECT_TRUE(test::all_close(yb.download(), expected, 1e-4f, 1e-4f));
  }
}

TEST_P(ConvTest, HalfWeightsMatchCpuWithRoundedWeights) {
  const ConvCase c = GetParam();
  const TensorShape in{c.in_c, c.h, c.w};
  const TensorShape out{c.out_c, conv_out_size(c.h, c.k, c.stride, c.pad), conv_out_size(c.w, c.k, c.stride, c.pad)};
  Layer l = random_layer(LayerOp::conv, c.in_c, c.out_c, c.k, c.stride, c.pad, c.relu, 31 + c.k);
  l.inputs = c.residual ? std::vector<int>{0, 1} : std::vector<int>{0};
  Layer rounded = l;  // the reference sees the weights as the kernel does: rounded to fp16
  for (auto& w : rounded.weights) w = glm::unpackHalf1x16(glm::packHalf1x16(w));
  const auto x = test::random_floats(in.count(), -1.0f, 1.0f, 15);
  const auto r = test::random_floats(out.count(), -1.0f, 1.0f, 16);
  const auto res = c.residual ? std::span<const float>(r) : std::span<const float>();
  TypedBuffer<float> xb(ctx(), x.size(), "x"), rb(ctx(), r.size(), "r"), yb(ctx(), out.count(), "y");
  xb.upload(x);
  rb.upload(r);
  yb.poison();
  Conv2d conv(ctx(), l, in, out, {ConvKernel::uniform, 8, 8, 64, true, true});
  test::run_once(ctx(), [&](auto& s) { conv.record(s, whole(xb), whole(yb), whole(rb)); });
  const auto y = yb.download();
  EXPECT_TRUE(test::all_close(y, conv2d_cpu(x, in, rounded, out, res), 1e-4f, 1e-4f));
  EXPECT_FALSE(test::all_close(y, conv2d_cpu(x, in, l, out, res), 1e-6f, 1e-6f)) << "weights were not rounded";
}

INSTANTIATE_TEST_SUITE_P(Shapes, ConvTest,
                         ::testing::Values(ConvCase{5, 13, 1, 1, 0, 23, 37, false, false},
                                           ConvCase{7, 9, 3, 1, 1, 23, 37, true, false},
                                           ConvCase{6, 11, 3, 2, 1, 23, 37, true, true},
                                           ConvCase{3, 10, 7, 2, 3, 31, 45, true, false},
                                           ConvCase{4, 17, 3, 1, 0, 9, 11, false, true},
                                           ConvCase{9, 5, 1, 2, 0, 15, 21, false, false},
                                           // widths that are multiples of 4: stride-1 rows load as vec4s
                                           ConvCase{7, 9, 3, 1, 1, 13, 40, true, true},
                                           ConvCase{6, 12, 1, 1, 0, 7, 20, false, false},
                                           // stride 2 on widths of 4n: vec4 rows through texel
                                           // buffers (the stem's shape; a stride-2 3×3 layer)
                                           ConvCase{3, 10, 7, 2, 3, 19, 48, true, false},
                                           ConvCase{6, 11, 3, 2, 1, 11, 40, true, true},
                                           // uniform kernel: 3 blocks of 8 channels per 64 KiB
                                           // range, 5 blocks in 2 dispatches (the second partial);
                                           // one block per range, 3 dispatches
                                           ConvCase{60, 33, 3, 2, 1, 9, 16, true, true},
                                           ConvCase{130, 20, 3, 1, 1, 5, 12, false, false}));

struct UpCase {
  std::uint32_t in_c, out_c, k, stride, pad, h, w;
  bool relu;
};
class ConvTransposeTest : public GpuTest, public ::testing::WithParamInterface<UpCase> {};

TEST_P(ConvTransposeTest, MatchesScatterReference) {
  const UpCase c = GetParam();
  const TensorShape in{c.in_c, c.h, c.w};
  const TensorShape out{c.out_c, conv_transpose_out_size(c.h, c.k, c.stride, c.pad),
                        conv_transpose_out_size(c.w, c.k, c.stride, c.pad)};
  const Layer l = random_layer(LayerOp::conv_transpose, c.in_c, c.out_c, c.k, c.stride, c.pad, c.relu, 21);
  const auto x = test::random_floats(in.count(), -1.0f, 1.0f, 8);
  TypedBuffer<float> xb(ctx(), x.size(), "x"), yb(ctx(), out.count(), "y");
  xb.upload(x);
  for (bool texels : {true, false}) {
    SCOPED_TRACE(texels ? "texel buffers" : "storage buffers");
    yb.poison();
    ConvTranspose up(ctx(), l, in, out, texels);
    if (!texels) {
      EXPECT_FALSE(up.texels());
    } else if (std::size_t{c.in_c} * c.k * c.k * 32 <= ctx().limits().maxUniformBufferRange) {
      EXPECT_TRUE(up.texels());  // the input and every output block's weights through texel views
    }
    test::run_once(ctx(), [&](auto& s) { up.record(s, whole(xb), whole(yb)); });
    EXPECT_TRUE(test::all_close(yb.download(), conv_transpose_cpu(x, in, l, out), 1e-4f, 1e-4f));
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, ConvTransposeTest,
                         ::testing::Values(UpCase{14, 14, 4, 2, 1, 15, 20, false}, UpCase{5, 11, 2, 2, 0, 7, 9, true},
                                           UpCase{3, 9, 3, 2, 1, 5, 13, false}, UpCase{6, 7, 4, 2, 1, 1, 1, false},
                                           UpCase{130, 9, 4, 2, 1, 3, 5, true}));  // storage-buffer weights

TEST_F(GpuTest, MaxPoolMatchesCpu) {
  // Odd widths take the per-float rows, widths of 4n with 4·stride a multiple of 4 the vec4 rows.
  for (auto [k, s, p, w] : {std::tuple{3u, 2u, 1u, 37u}, std::tuple{2u, 2u, 0u, 37u}, std::tuple{3u, 1u, 1u, 37u},
                            std::tuple{3u, 2u, 1u, 40u}, std::tuple{2u, 2u, 0u, 44u}, std::tuple{3u, 1u, 1u, 36u}}) {
    const TensorShape in{5, 23, w};
    const TensorShape out{5, conv_out_size(in.h, k, s, p), conv_out_size(in.w, k, s, p)};
    Layer l;
    l.kernel = k, l.stride = s, l.pad = p;
    const auto x = test::random_floats(in.count(), -1.0f, 1.0f, 9 + k);
    TypedBuffer<float> xb(ctx(), x.size(), "x"), yb(ctx(), out.count(), "y");
    xb.upload(x);
    for (bool texels : {true, false}) {
      yb.poison();
      MaxPool pool(ctx(), l, in, out, texels);
      EXPECT_EQ(pool.texels(), texels);
      test::run_once(ctx(), [&](auto& st) { pool.record(st, whole(xb), whole(yb)); });
      EXPECT_TRUE(test::all_equal<float>(yb.download(), max_pool_cpu(x, in, l, out)))
          << k << " " << s << " " << p << " " << w << (texels ? " texels" : " storage");
    }
  }
}

TEST_F(GpuTest, EltwiseAddAndReluMatchCpu) {
  // 127·61·3 values: not a multiple of 4, so the storage kernel; 127·61·4: the texel kernel.
  for (const std::size_t n : {std::size_t{127} * 61 * 3, std::size_t{127} * 61 * 4}) {
    const auto a = test::random_floats(n, -1.0f, 1.0f, 1), b = test::random_floats(n, -1.0f, 1.0f, 2);
    TypedBuffer<float> ab(ctx(), n, "a"), bb(ctx(), n, "b"), yb(ctx(), n, "y");
    ab.upload(a);
    bb.upload(b);
    for (auto [add, relu] : {std::pair{true, true}, std::pair{true, false}, std::pair{false, true}})
      for (bool texels : {true, false}) {
        SCOPED_TRACE(::testing::Message() << n << " values, add " << add << ", relu " << relu << ", texels " << texels);
        Eltwise e(ctx(), n, add, relu, texels);
        EXPECT_EQ(e.texels(), texels && n % 4 == 0);
        yb.poison();
        test::run_once(ctx(), [&](auto& s) { e.record(s, whole(ab), whole(bb), whole(yb)); });
        EXPECT_TRUE(test::all_equal<float>(yb.download(), eltwise_cpu(a, b, add, relu)));
      }
  }
}

TEST_F(GpuTest, SoftmaxAndArgmaxMatchCpu) {
  const TensorShape shape{14, 29, 41};
  auto x = test::random_floats(shape.count(), -8.0f, 8.0f, 4);
  x[0] = 200.0f;  // large logits must not overflow
  TypedBuffer<float> xb(ctx(), x.size(), "x"), yb(ctx(), x.size(), "y");
  TypedBuffer<std::uint32_t> lb(ctx(), std::size_t{shape.h} * shape.w, "labels");
  xb.upload(x);
  yb.poison();
  lb.poison();
  Softmax softmax(ctx(), shape);
  Argmax argmax(ctx(), shape);
  test::run_once(ctx(), [&](auto& s) {
    softmax.record(s, whole(xb), whole(yb));
    argmax.record(s, whole(yb), whole(lb));
  });
  const auto prob = softmax_cpu(x, shape);
  EXPECT_TRUE(test::all_close(yb.download(), prob, 1e-6f, 1e-5f));
  EXPECT_TRUE(test::all_equal<std::uint32_t>(lb.download(), argmax_cpu(x, shape)));
  EXPECT_FLOAT_EQ(prob[0], 1.0f);
}

TEST_F(GpuTest, PreprocessMatchesCpuAndImagenetConstants) {
  const std::uint32_t w = 127, h = 61;
  std::vector<std::uint8_t> rgb(std::size_t{w} * h * 3 + 3, 0);  // rounded up to whole words
  std::mt19937 rng(3);
  for (auto& v : rgb) v = static_cast<std::uint8_t>(rng());
  rgb[0] = 255, rgb[1] = 0, rgb[2] = 128;
  TypedBuffer<std::uint8_t> in(ctx(), rgb.size(), "rgb8");
  in.upload(rgb);
  TypedBuffer<float> out(ctx(), std::size_t{w} * h * 3, "x");
  const auto expected = preprocess_cpu(rgb, w, h);
  // 127 × 61 pixels: the last invocation's quad has 3 of its 4 pixels.
  for (bool texels : {true, false}) {
    SCOPED_TRACE(texels ? "texel buffer" : "storage buffer");
    out.poison();
    Preprocess pre(ctx(), w, h, texels);
    EXPECT_EQ(pre.texels(), texels);
    test::run_once(ctx(), [&](auto& s) { pre.record(s, whole(in), whole(out)); });
    EXPECT_TRUE(test::all_close(out.download(), expected, 1e-6f, 1e-6f));
  }
  // Independent of the shared function: torchvision's Normalize on pixel 0.
  EXPECT_NEAR(expected[0], (1.0f - 0.485f) / 0.229f, 1e-5f);
  EXPECT_NEAR(expected[std::size_t{w} * h], (0.0f - 0.456f) / 0.224f, 1e-5f);
  EXPECT_NEAR(expected[2 * std::size_t{w} * h], (128.0f / 255.0f - 0.406f) / 0.225f, 1e-5f);
}

TEST(ConvWeights, PackingPadsBlocksWithZeros) {
  std::vector<float> w(3 * 2 * 1 * 1);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = float(i + 1);  // [oc=3][ic=2]
  const auto packed = pack_weights(w, 3, 2, 1, 4, false);
  ASSERT_EQ(packed.size(), 8u);  // one block of 4 channels × 2 inputs
  EXPECT_EQ(packed, (std::vector<float>{1, 3, 5, 0, 2, 4, 6, 0}));
}

}  // namespace
}  // namespace semap::cnn
