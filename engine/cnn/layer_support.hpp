// What the layer drivers share: views of tensors inside buffers and their checks, weight
// uploads, and the blocked weight layouts the convolution kernels read.
#pragma once

#include "cnn/cnn_params.hpp"
#include "gpu/buffer.hpp"
#include "gpu/command_stream.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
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

constexpr std::uint32_t div_up(std::size_t a, std::size_t b) { return static_cast<std::uint32_t>((a + b - 1) / b); }

// Throws std::invalid_argument naming `what` when the view has no buffer or holds fewer than
// `floats` floats.
void check_view(const TensorView& v, std::size_t floats, const char* what);

// A device buffer named `name` holding `values`.
gpu::TypedBuffer<float> upload_floats(gpu::Context& ctx, const std::vector<float>& values, std::string name);

// Packs k×k weights [oc][ic][k][k] (or, transposed, [ic][oc][k][k]) into the kernels'
// [oc_block][ic][k][k][block] layout, zero-padded to whole blocks of `block` channels.
std::vector<float> pack_weights(std::span<const float> w, std::uint32_t oc, std::uint32_t ic, std::uint32_t k,
                                std::uint32_t block, bool transposed);
std::vector<float> pack_bias(std::span<const float> b, std::uint32_t block);

// The direct layout, with every block's weights starting at a uniform-buffer offset.
std::vector<float> pack_uniform(const std::vector<float>& packed, std::size_t block_floats, std::size_t stride_floats);
// Bytes from one block's weights to the next when a block of `vecs` vec4s is bound as a uniform
// buffer at its own offset (the device's minimum uniform offset alignment, at least 16).
std::size_t uniform_stride(const gpu::Context& ctx, std::uint32_t vecs);

// The push constants of one output-channel block of the uniform-weight kernels.
inline shader::ConvBlockParams block_params(const shader::ConvParams& conv, std::uint32_t block) {
  return {.conv = conv, .block = block, .pad0 = 0u, .pad1 = 0u, .pad2 = 0u};
}

}  // namespace semap::cnn
