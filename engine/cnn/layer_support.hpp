// What the layer drivers share: views of tensors inside buffers and their checks, weight
// uploads, and the blocked weight layouts the convolution kernels read.
#pragma once

#include "cnn/cnn_params.hpp"
#include "gpu/buffer.hpp"
#include "gpu/command_stream.hpp"

#include <array>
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

// Reading activations through uniform texel buffers (shaders/cnn/act_in.glsl, the cnn/*_texels
// kernels): llvmpipe gathers texel fetches where a storage-buffer load loops over the SIMD
// lanes. Vulkan guarantees only 65,536 texels per view (maxTexelBufferElements), so a kernel
// takes the texel path only where its ranges of `bytes` bytes, as 4-byte texels, fit the device.
bool texels_fit(const gpu::Context& ctx, std::size_t bytes);
// The view as a kernel's float input: an R32F texel view (texels) or a storage-buffer range.
gpu::BufferUse read_floats(const TensorView& v, bool texels);
// The same bytes as vec4s: an RGBA32F texel view, its range rounded up to whole 16-byte texels
// where the buffer has them (the network's tensors are 64-byte aligned), else down; a view of
// fewer than 4 floats is bound as R32F (the kernels read vec4s only from rows of 4n floats).
gpu::BufferUse read_vec4s(const TensorView& v, bool texels);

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

// A workgroup width for `invocations` independent invocations along x: the fewest groups of at
// most the device's linear width (gpu::linear_workgroup) that hold them, each then narrowed to
// whole subgroups. On lavapipe a workgroup runs on one CPU thread and its idle lanes cost as much
// as busy ones: 20 invocations in one 64-wide group leave 69 % of it idle, in a 24-wide one 17 %.
std::uint32_t fitted_workgroup(const gpu::Context& ctx, std::size_t invocations);
// Workgroups for `invocations` invocations of a kernel that numbers them
// gl_GlobalInvocationID.x + gl_GlobalInvocationID.y · gl_NumWorkGroups.x · width (and checks
// the bound): x up to the device's maxComputeWorkGroupCount, the rest in y.
std::array<std::uint32_t, 3> flat_groups(const gpu::Context& ctx, std::size_t invocations, std::uint32_t width);

// The push constants of a dispatch of the uniform-weight kernels: its first output-channel
// block, and the vec4s between consecutive blocks' weights in its uniform range.
inline shader::ConvBlockParams block_params(const shader::ConvParams& conv, std::uint32_t block,
                                            std::uint32_t block_vecs = 0) {
  return {.conv = conv, .block = block, .block_vecs = block_vecs, .pad1 = 0u, .pad2 = 0u};
}

}  // namespace semap::cnn
