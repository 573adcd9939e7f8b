// The layer kernels of shaders/cnn/ and their CPU references, one driver class per kernel
// (same name as the shader). A driver builds its pipeline and uploads its weights up front and
// only records into a stream it does not own. Tensors are NCHW float32 views into buffers.
#pragma once

#include "cnn/cnn_params.hpp"
#include "cnn/model.hpp"
#include "gpu/command_stream.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace semap::cnn {

// A tensor's bytes inside a buffer (the network's arena, or a whole buffer in tests).
struct TensorView {
  gpu::Buffer* buffer = nullptr;
  std::size_t offset = 0;
  std::size_t bytes = 0;
  gpu::BufferUse read() const { return gpu::reads(*buffer, offset, bytes); }
  gpu::BufferUse write() const { return gpu::writes(*buffer, offset, bytes); }
};
TensorView whole(gpu::Buffer& b);

// Which convolution kernel runs a layer and its register block: each invocation computes
// `pixels` outputs along x for `channels` output channels; `workgroup` invocations per group
// (a multiple of the subgroup). direct (cnn/conv2d): channels a multiple of 4, weights read as
// vec4s. broadcast (cnn/conv2d_broadcast): channels a multiple of the subgroup size, each lane
// loads one weight and subgroupBroadcast shares it (for devices where loads dominate, such as
// lavapipe). uniform (cnn/conv2d_uniform): as direct, but each output-channel block's weights
// come from a uniform buffer, one dispatch per block (lavapipe gathers uniform loads as
// vectors). Chosen per device and layer shape by choose_blocking; measured in benchmarks/cnn.
enum class ConvKernel { direct, broadcast, uniform };
struct ConvBlocking {
  ConvKernel kernel = ConvKernel::direct;
  std::uint32_t pixels = 4;
  std::uint32_t channels = 8;
  std::uint32_t workgroup = 64;
  bool vec4_rows = true;  // stride-1 rows as vec4 loads where the row width allows
  // Weights stored as fp16 (uniform kernel, 8 channels): half the weight loads and bytes, at
  // the accuracy cost measured in tests/cnn and benchmarks/cnn. Activations stay fp32.
  bool half_weights = false;
};
ConvBlocking choose_blocking(const gpu::Context& ctx, std::uint32_t kernel, std::uint32_t stride, TensorShape out,
                             std::uint32_t in_c);
// Whether the device runs cnn/conv2d_broadcast (compute subgroups with ballot operations).
bool supports_broadcast(const gpu::Context& ctx);

// cnn/conv2d: conv (+bias) (+residual) (+ReLU); layer.inputs.size() == 2 means a residual input.
class Conv2d {
public:
  Conv2d(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, ConvBlocking blocking);
  void record(gpu::CommandStream& s, TensorView in, TensorView out, TensorView residual = {}) const;
  const ConvBlocking& blocking() const { return blocking_; }

private:
  shader::ConvParams params_{};
  ConvBlocking blocking_;
  bool residual_;
  std::size_t block_bytes_ = 0;  // uniform kernel: bytes between blocks' weights
  gpu::Kernel kernel_;
  gpu::TypedBuffer<float> weights_, bias_;
};

// cnn/conv_transpose (cnn/conv_transpose_uniform where a block of 8 output channels' weights
// fits a uniform buffer).
class ConvTranspose {
public:
  ConvTranspose(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out);
  void record(gpu::CommandStream& s, TensorView in, TensorView out) const;

private:
  shader::ConvParams params_{};
  std::uint32_t stride_;
  std::size_t block_bytes_;  // uniform-buffer kernel: bytes between blocks' weights; 0: storage buffer
  gpu::Kernel kernel_;
  gpu::TypedBuffer<float> weights_, bias_;
};

// cnn/max_pool
class MaxPool {
public:
  MaxPool(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out);
  void record(gpu::CommandStream& s, TensorView in, TensorView out) const;

private:
  shader::PoolParams params_{};
  gpu::TypedKernel<shader::PoolParams> kernel_;
};

// cnn/eltwise: a + b or a alone, optionally followed by ReLU.
class Eltwise {
public:
  Eltwise(gpu::Context& ctx, std::size_t count, bool add, bool relu);
  void record(gpu::CommandStream& s, TensorView a, TensorView b, TensorView out) const;

private:
  shader::EltwiseParams params_{};
  gpu::TypedKernel<shader::EltwiseParams> kernel_;
};

// cnn/softmax over channels; cnn/argmax (class map, uint per pixel); cnn/preprocess (RGB8 ->
// normalised planar input).
class Softmax {
public:
  Softmax(gpu::Context& ctx, TensorShape shape);
  void record(gpu::CommandStream& s, TensorView in, TensorView out) const;

private:
  shader::PlaneParams params_{};
  gpu::TypedKernel<shader::PlaneParams> kernel_;
};

class Argmax {
public:
  Argmax(gpu::Context& ctx, TensorShape shape);
  void record(gpu::CommandStream& s, TensorView scores, TensorView labels) const;

private:
  shader::PlaneParams params_{};
  gpu::TypedKernel<shader::PlaneParams> kernel_;
};

class Preprocess {
public:
  Preprocess(gpu::Context& ctx, std::uint32_t width, std::uint32_t height);
  // rgb8: width·height·3 bytes, interleaved R, G, B (buffer rounded up to whole words).
  void record(gpu::CommandStream& s, TensorView rgb8, TensorView out) const;

private:
  shader::PlaneParams params_{};
  gpu::TypedKernel<shader::PlaneParams> kernel_;
};

// CPU references (plain loops, double accumulation for the convolutions).
std::vector<float> conv2d_cpu(std::span<const float> in, TensorShape in_shape, const Layer& layer,
                              TensorShape out_shape, std::span<const float> residual = {});
std::vector<float> conv_transpose_cpu(std::span<const float> in, TensorShape in_shape, const Layer& layer,
                                      TensorShape out_shape);
std::vector<float> max_pool_cpu(std::span<const float> in, TensorShape in_shape, const Layer& layer,
                                TensorShape out_shape);
std::vector<float> eltwise_cpu(std::span<const float> a, std::span<const float> b, bool add, bool relu);
std::vector<float> softmax_cpu(std::span<const float> in, TensorShape shape);
std::vector<std::uint32_t> argmax_cpu(std::span<const float> scores, TensorShape shape);
std::vector<float> preprocess_cpu(std::span<const std::uint8_t> rgb8, std::uint32_t width, std::uint32_t height);

// Packs k×k weights [oc][ic][k][k] (or, transposed, [ic][oc][k][k]) into the kernels'
// [oc_block][ic][k][k][block] layout, zero-padded to whole blocks of `block` channels.
std::vector<float> pack_weights(std::span<const float> w, std::uint32_t oc, std::uint32_t ic, std::uint32_t k,
                                std::uint32_t block, bool transposed);
std::vector<float> pack_bias(std::span<const float> b, std::uint32_t block);

}  // namespace semap::cnn
