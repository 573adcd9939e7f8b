// Winograd F(2×2, 3×3) and F(4×4, 3×3): the CPU reference against the direct convolution
// (conv2d_cpu), and the three kernels against both references on random odd shapes (paddings
// 0–2, residual, ReLU, more input channels than one uniform range of weights holds), outputs
// and scratch poisoned.
#include "cnn/conv2d.hpp"
#include "cnn/winograd.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"

#include <algorithm>
#include <cmath>

namespace semap::cnn {
namespace {

using gpu::TypedBuffer;
using test::GpuTest;

struct WinoCase {
  std::uint32_t in_c, out_c, pad, h, w;
  bool relu, residual;
};

Layer random_conv3(const WinoCase& c, std::uint32_t seed) {
  Layer l;
  l.name = "wino";
  l.kernel = 3, l.stride = 1, l.pad = c.pad, l.relu = c.relu;
  l.inputs = c.residual ? std::vector<int>{0, 1} : std::vector<int>{0};
  l.weights = test::random_floats(std::size_t{c.out_c} * c.in_c * 9, -0.5f, 0.5f, seed);
  l.bias = test::random_floats(c.out_c, -0.5f, 0.5f, seed + 1);
  return l;
}

TensorShape out_shape(const WinoCase& c) {
  return {c.out_c, conv_out_size(c.h, 3, 1, c.pad), conv_out_size(c.w, 3, 1, c.pad)};
}

// The error of the transforms in float, relative to values of order 1 after summing over the
// input channels: F(4×4)'s entries (up to 8 in Aᵀ, 5 in Bᵀ) cost about 30× F(2×2)'s.
float direct_tolerance(std::uint32_t m) { return m == 4 ? 2e-4f : 1e-5f; }

class WinogradTest : public GpuTest, public ::testing::WithParamInterface<WinoCase> {};

// One case's layer, input, residual (bound only where the case adds one) and direct result,
// drawn as the tests always drew them: the layer from seed (its bias from seed + 1), the input
// from seed + 1, the residual from seed + 2.
struct WinoInputs {
  WinoInputs(const WinoCase& c, std::uint32_t seed)
      : in{c.in_c, c.h, c.w},
        out(out_shape(c)),
        l(random_conv3(c, seed)),
        x(test::random_floats(in.count(), -1.0f, 1.0f, seed + 1)),
        r(test::random_floats(out.count(), -1.0f, 1.0f, seed + 2)),
        residual(c.residual),
        direct(conv2d_cpu(x, in, l, out, res())) {}
  std::span<const float> res() const { return residual ? std::span<const float>(r) : std::span<const float>(); }

  TensorShape in, out;
  Layer l;
  std::vector<float> x, r;
  bool residual;
  std::vector<float> direct;
};

TEST_P(WinogradTest, CpuReferenceMatchesDirectConvolution) {
  const WinoCase c = GetParam();
  const WinoInputs t(c, 3);
  const auto& [in, out, l, x, r, residual, direct] = t;
  const auto res = t.res();
  for (std::uint32_t m : {2u, 4u}) {
    SCOPED_TRACE(::testing::Message() << "F(" << m << "x" << m << ", 3x3)");
    const float tol = direct_tolerance(m) * std::sqrt(float(c.in_c));
    EXPECT_TRUE(test::all_close(winograd_conv_cpu(x, in, l, out, m, res), direct, tol, tol));
  }
}

TEST_P(WinogradTest, KernelsMatchWinogradAndDirectReferences) {
  const WinoCase c = GetParam();
  const WinoInputs t(c, 7);
  const auto& [in, out, l, x, r, residual, direct] = t;
  const auto res = t.res();
  TypedBuffer<float> xb(ctx(), x.size(), "x"), rb(ctx(), r.size(), "r"), yb(ctx(), out.count(), "y");
  xb.upload(x);
  rb.upload(r);
  for (std::uint32_t m : {2u, 4u})
    for (std::uint32_t tiles : {4u, 8u, 16u})
      for (bool uniform_tiles : {false, true}) {
        // The transforms through texel buffers (the default) and storage buffers, alternating.
        const bool texels = (tiles != 4) != uniform_tiles;
        SCOPED_TRACE(::testing::Message() << "F(" << m << "x" << m << ", 3x3), " << tiles << " tiles per invocation"
                                          << (uniform_tiles ? ", uniform tiles" : "")
                                          << (texels ? ", texel buffers" : ", storage buffers"));
        WinogradConv conv(ctx(), l, in, out, {m, tiles, uniform_tiles, texels});
        EXPECT_EQ(conv.uniform_tiles(), uniform_tiles);  // every case's slices fit a uniform range
        // The uniform-tile products read weights and tiles through texel views with texels on.
        EXPECT_EQ(conv.gemm_texels(), uniform_tiles && texels);
        if (conv.gemm_texels()) EXPECT_EQ(conv.gemm_dispatches(), 1u);
        EXPECT_EQ(conv.input_texels(), texels);
        EXPECT_EQ(conv.output_texels(), texels);
        if (c.in_c == 130 && m == 4 && !uniform_tiles) {
          EXPECT_EQ(conv.gemm_dispatches(), 2u);
        }
        gpu::Buffer scratch(ctx(), conv.scratch_bytes(), "scratch");
        scratch.fill_bytes(0xFF);
        yb.poison();
        test::run_once(ctx(), [&](auto& s) { conv.record(s, whole(xb), whole(yb), whole(rb), whole(scratch)); });
        const auto y = yb.download();
        // Same algorithm, same order: only the device's contraction of multiply-adds differs, so
        // a tenth of the bound against the direct convolution (and at least 2e-5).
        const float tol = direct_tolerance(m) * std::sqrt(float(c.in_c));
        const float tight = std::max(2e-5f, tol / 10);
        EXPECT_TRUE(test::all_close(y, winograd_conv_cpu(x, in, l, out, m, res), tight, tight));
        EXPECT_TRUE(test::all_close(y, direct, tol, tol));
      }
}

INSTANTIATE_TEST_SUITE_P(Shapes, WinogradTest,
                         ::testing::Values(WinoCase{7, 9, 1, 23, 37, true, false},
                                           WinoCase{5, 13, 0, 9, 11, false, true},
                                           WinoCase{6, 17, 1, 13, 40, true, true},
                                           WinoCase{4, 8, 2, 5, 6, false, false},
                                           WinoCase{3, 4, 1, 1, 1, true, false},
                                           // 130 input channels: 15 chunks of weights per
                                           // uniform range, so F(4×4)'s 36 × 4 chunks take two
                                           // dispatches of 8 ranges, the second partial
                                           WinoCase{130, 30, 1, 7, 9, true, true}));

// The products' two mappings of invocations (cnn/winograd_gemm_uniform FLAT): workgroup rows of
// (position, output block) over many tiles, and (output block, tile block) pairs for few tiles
// and many output blocks; each against the reference, outputs and scratch poisoned.
TEST_F(GpuTest, WinogradProductsMapTilesOrOutputBlocks) {
  for (const auto& [c, flat] : {std::pair{WinoCase{4, 8, 1, 60, 80, true, false}, false},
                                std::pair{WinoCase{8, 64, 1, 7, 9, true, true}, true},
                                std::pair{WinoCase{16, 40, 1, 15, 20, false, true}, true}}) {
    SCOPED_TRACE(::testing::Message() << c.in_c << "->" << c.out_c << " at " << c.h << "x" << c.w);
    const WinoInputs t(c, 11);
    TypedBuffer<float> xb(ctx(), t.x.size(), "x"), rb(ctx(), t.r.size(), "r"), yb(ctx(), t.out.count(), "y");
    xb.upload(t.x);
    rb.upload(t.r);
    // Both products kernels: weights and tiles through texel views (texels on) and through
    // uniform ranges, six positions per dispatch (texels off).
    for (bool texels : {true, false}) {
      SCOPED_TRACE(texels ? "texel buffers" : "uniform buffers");
      WinogradConv conv(ctx(), t.l, t.in, t.out, {4, 4, true, texels});
      ASSERT_TRUE(conv.uniform_tiles());
      EXPECT_EQ(conv.gemm_texels(), texels);
      EXPECT_EQ(conv.gemm_flat(), flat);
      gpu::Buffer scratch(ctx(), conv.scratch_bytes(), "scratch");
      scratch.fill_bytes(0xFF);
      yb.poison();
      test::run_once(ctx(), [&](auto& s) { conv.record(s, whole(xb), whole(yb), whole(rb), whole(scratch)); });
      const float tol = direct_tolerance(4) * std::sqrt(float(c.in_c));
      EXPECT_TRUE(test::all_close(yb.download(), winograd_conv_cpu(t.x, t.in, t.l, t.out, 4, t.res()),
                                  std::max(2e-5f, tol / 10), std::max(2e-5f, tol / 10)));
    }
  }
}

TEST_F(GpuTest, WinogradRefusesOtherConvolutions) {
  Layer l = random_conv3({4, 4, 1, 8, 8, false, false}, 1);
  l.stride = 2;
  l.name = "stage8.conv1";
  try {
    WinogradConv conv(ctx(), l, {4, 8, 8}, {4, 4, 4}, {2, 8});
    FAIL() << "a stride-2 layer was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stage8.conv1"), std::string::npos) << e.what();
  }
  l.stride = 1;
  EXPECT_THROW(WinogradConv(ctx(), l, {4, 8, 8}, {4, 8, 8}, {3, 8}), std::invalid_argument);
  EXPECT_THROW(WinogradConv(ctx(), l, {4, 8, 8}, {4, 8, 8}, {2, 6}), std::invalid_argument);
}

}  // namespace
}  // namespace semap::cnn
