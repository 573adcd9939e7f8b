// cnn/winograd_input, cnn/winograd_gemm, cnn/winograd_output: a 3×3 stride-1 convolution
// (+bias) (+residual) (+ReLU) by Winograd's F(m×m, 3×3), m = 2 or 4 (shaders/common/winograd.glsl):
// 2.25× (m = 2) or 4× (m = 4) fewer multiplies than the direct kernels, for two passes over
// transformed tiles in a scratch buffer. The filters are transformed once, here, in double
// precision. Chosen per layer by choose_blocking (conv2d.hpp); the CPU reference runs the same
// algorithm in the same order, so a kernel is checked against it tightly and against the direct
// reference (conv2d_cpu) within the transform's rounding error.
#pragma once

#include "cnn/layer_support.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"
#include "gpu/shader_math.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace semap::shader {
#include "common/winograd.glsl"
}  // namespace semap::shader
SEMAP_STD430_SIZE(semap::shader::WinogradParams, 64);

namespace semap::cnn {

struct WinogradBlocking {
  std::uint32_t m = 2;       // outputs per tile side: 2 or 4
  std::uint32_t tiles = 8;   // tiles per invocation of the matrix products: 4, 8 or 16
  // The products read the tiles through uniform buffers (cnn/winograd_gemm_uniform) where one
  // position's tiles and weights each fit a uniform range; false: always cnn/winograd_gemm.
  bool uniform_tiles = true;
  // The transforms read the input, the products and the residual through uniform texel buffers
  // (cnn/winograd_input_texels, cnn/winograd_output_texels) where the device's
  // maxTexelBufferElements allows; false, or over that limit: storage buffers. With uniform_tiles,
  // the products read their weights and tiles through texel buffers too (one dispatch for every
  // position: cnn/winograd_gemm_uniform_texels).
  bool texels = true;
};

// Whether a layer is a convolution Winograd F(m×m, 3×3) computes: 3×3, stride 1, padding ≤ 2.
bool winograd_applies(const Layer& layer);

class WinogradConv {
public:
  WinogradConv(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, WinogradBlocking blocking);
  // Bytes of the transformed tiles and products record() keeps in its scratch view (the network
  // shares one scratch buffer between its layers). The view's offset must be a multiple of the
  // device's storage and uniform offset alignments (record() says so otherwise).
  std::size_t scratch_bytes() const { return plan_.products_offset + plan_.products_bytes; }
  void record(gpu::CommandStream& s, TensorView in, TensorView out, TensorView residual, TensorView scratch) const;
  const WinogradBlocking& blocking() const { return blocking_; }
  std::uint32_t gemm_dispatches() const { return plan_.gemm_dispatches; }
  bool uniform_tiles() const { return plan_.uniform_tiles; }  // which products kernel runs
  bool gemm_texels() const { return plan_.gemm_texels; }  // ... and whether through texel buffers
  bool gemm_flat() const { return plan_.gemm_flat; }  // cnn/winograd_gemm_uniform's mapping (FLAT)
  bool input_texels() const { return plan_.input_texels; }    // which transform kernels run
  bool output_texels() const { return plan_.output_texels; }

private:
  struct Plan {
    shader::WinogradParams params{};
    std::uint32_t chunks_per_range = 1;  // chunks in one uniform-buffer range
    std::uint32_t chunks_per_dispatch = 1, gemm_dispatches = 1;
    std::size_t chunk_bytes = 0;  // one chunk's weights in the uniform buffer, aligned
    std::size_t tiles_bytes = 0, products_offset = 0, products_bytes = 0;
    std::uint32_t gemm_workgroup = 64;
    bool gemm_flat = false;  // cnn/winograd_gemm_uniform FLAT: x numbers (output block, tile block)
    std::uint32_t input_workgroup = 64, output_workgroup = 64;  // the transforms' (fitted_workgroup)
    std::array<std::uint32_t, 3> input_groups{}, output_groups{};  // their dispatches (flat_groups)
    bool uniform_tiles = false;  // cnn/winograd_gemm_uniform: kSlots positions per dispatch
    // cnn/winograd_gemm_uniform_texels: weights and tiles through texel buffers, one dispatch
    bool gemm_texels = false;
    std::size_t uniform_align = 16;  // the scratch offset alignment: uniform (and texel) views, at least 16
    bool input_texels = false, output_texels = false;  // the transforms' texel variants
  };
  static Plan plan(const gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, WinogradBlocking b);

  WinogradBlocking blocking_;
  bool residual_;
  Plan plan_;
  gpu::TypedKernel<shader::WinogradParams> input_, gemm_, output_;
  gpu::TypedBuffer<float> weights_, bias_;
};

// U = G g Gᵀ for every (output channel, input channel), as [position][out_c][in_c] (T² positions,
// T = m + 2), computed in double precision and rounded once.
std::vector<float> winograd_filters(std::span<const float> weights, std::uint32_t out_c, std::uint32_t in_c,
                                    std::uint32_t m);

// CPU reference: the same transforms, products and sums, in float and in the kernels' order.
std::vector<float> winograd_conv_cpu(std::span<const float> in, TensorShape in_shape, const Layer& layer,
                                     TensorShape out_shape, std::uint32_t m, std::span<const float> residual = {});

}  // namespace semap::cnn
