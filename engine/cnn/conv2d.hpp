// cnn/conv2d and its variants cnn/conv2d_broadcast and cnn/conv2d_uniform: convolution with
// stride and padding (+bias) (+residual) (+ReLU), the register blocking that picks the variant,
// and the CPU reference.
#pragma once

#include "cnn/cnn_params.hpp"
#include "cnn/layer_support.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace semap::cnn {

// Which convolution kernel runs a layer and its register block: each invocation computes
// `pixels` outputs along x for `channels` output channels; `workgroup` invocations per group
// (a multiple of the subgroup). direct (cnn/conv2d): channels a multiple of 4, weights read as
// vec4s. broadcast (cnn/conv2d_broadcast): channels a multiple of the subgroup size, each lane
// loads one weight and subgroupBroadcast shares it (for devices where loads dominate, such as
// lavapipe). uniform (cnn/conv2d_uniform): as direct, but each output-channel block's weights
// come from a uniform buffer, one dispatch per block (lavapipe gathers uniform loads as
// vectors). winograd (cnn/winograd_*, winograd.hpp): 3×3 stride-1 layers by Winograd's
// F(m×m, 3×3), m = `tile`, `pixels` tiles per invocation of its matrix products; run by
// WinogradConv, not Conv2d. Chosen per device and layer shape by choose_blocking; measured in
// benchmarks/cnn.
enum class ConvKernel { direct, broadcast, uniform, winograd };
struct ConvBlocking {
  ConvKernel kernel = ConvKernel::direct;
  std::uint32_t pixels = 4;
  std::uint32_t channels = 8;
  std::uint32_t workgroup = 64;
  bool vec4_rows = true;  // stride-1 rows as vec4 loads where the row width allows
  // Weights stored as fp16 (uniform kernel, 8 channels): half the weight loads and bytes, at
  // the accuracy cost measured in tests/cnn and benchmarks/cnn. Activations stay fp32.
  bool half_weights = false;
  std::uint32_t tile = 0;  // winograd: outputs per tile side (2 or 4)
  // uniform (and winograd): read the input through uniform texel buffers (cnn/conv2d_uniform_texels)
  // where the device's maxTexelBufferElements allows; false, or over that limit: storage buffers.
  bool texels = true;
};
// The direct kernels' blocking for a k×k convolution with the given stride.
ConvBlocking choose_blocking(const gpu::Context& ctx, std::uint32_t kernel, std::uint32_t stride, TensorShape out,
                             std::uint32_t in_c);
// A layer's kernel: Winograd F(winograd_tile × winograd_tile, 3×3) where the layer is 3×3 stride 1
// and a chunk of its transformed weights fits a uniform buffer (winograd_tile 0: never), else
// the direct blocking above.
ConvBlocking choose_blocking(const gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out,
                             std::uint32_t winograd_tile);
// Whether the device runs cnn/conv2d_broadcast (compute subgroups with ballot operations).
bool supports_broadcast(const gpu::Context& ctx);

// cnn/conv2d: conv (+bias) (+residual) (+ReLU); layer.inputs.size() == 2 means a residual input.
class Conv2d {
public:
  Conv2d(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, ConvBlocking blocking);
  void record(gpu::CommandStream& s, TensorView in, TensorView out, TensorView residual = {}) const;
  const ConvBlocking& blocking() const { return blocking_; }
  bool texels() const { return texels_; }  // whether the input and the weights are read through texel buffers
  std::uint32_t dispatches() const;        // dispatches record() makes

private:
  shader::ConvParams params_{};
  ConvBlocking blocking_;
  bool residual_;
  std::size_t block_bytes_ = 0;  // uniform kernel: bytes between blocks' weights
  bool texels_ = false;
  std::uint32_t blocks_per_dispatch_ = 1;  // uniform kernel: blocks in one bound range (texels: all)
  std::uint32_t kernel_size_ = 1;  // k of the k×k kernel (for the dispatch profile)
  gpu::Kernel kernel_;
  gpu::TypedBuffer<float> weights_, bias_;
};

// CPU reference (plain loops, double accumulation).
std::vector<float> conv2d_cpu(std::span<const float> in, TensorShape in_shape, const Layer& layer,
                              TensorShape out_shape, std::span<const float> residual = {});

}  // namespace semap::cnn
