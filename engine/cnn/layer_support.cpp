#include "cnn/layer_support.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace semap::cnn {

void check_view(const TensorView& v, std::size_t floats, const char* what) {
  if (!v.buffer) throw std::invalid_argument(std::string("cnn: ") + what + " has no buffer");
  v.buffer->check_range(v.offset, floats * 4, what);
  if (v.bytes && v.bytes < floats * 4) throw std::invalid_argument(std::string("cnn: ") + what + " view too small");
}

gpu::TypedBuffer<float> upload_floats(gpu::Context& ctx, const std::vector<float>& values, std::string name) {
  gpu::TypedBuffer<float> b(ctx, values.size(), std::move(name));
  b.upload(values);
  return b;
}

TensorView whole(gpu::Buffer& b) { return {&b, 0, b.bytes()}; }

bool texels_fit(const gpu::Context& ctx, std::size_t bytes) { return gpu::texels_fit(ctx, VK_FORMAT_R32_SFLOAT, bytes); }

namespace {
std::size_t view_bytes(const TensorView& v) {
  return v.bytes ? v.bytes : v.buffer->bytes() - std::min(v.offset, v.buffer->bytes());
}
}  // namespace

gpu::BufferUse read_floats(const TensorView& v, bool texels) {
  if (!texels) return v.read();
  return gpu::reads_texels(*v.buffer, VK_FORMAT_R32_SFLOAT, v.offset, view_bytes(v) / 4 * 4);
}

gpu::BufferUse read_vec4s(const TensorView& v, bool texels) {
  if (!texels) return v.read();
  const std::size_t bytes = view_bytes(v);
  std::size_t vec_bytes = (bytes + 15) / 16 * 16;
  if (v.offset + vec_bytes > v.buffer->bytes()) vec_bytes = bytes / 16 * 16;
  if (vec_bytes == 0) return read_floats(v, true);
  return gpu::reads_texels(*v.buffer, VK_FORMAT_R32G32B32A32_SFLOAT, v.offset, vec_bytes);
}

std::vector<float> pack_weights(std::span<const float> w, std::uint32_t oc, std::uint32_t ic, std::uint32_t k,
                                std::uint32_t block, bool transposed) {
  const std::uint32_t blocks = div_up(oc, block);
  const std::size_t kk = std::size_t{k} * k;
  if (w.size() != std::size_t{oc} * ic * kk) throw std::invalid_argument("cnn: weight count does not match the shape");
  std::vector<float> packed(std::size_t{blocks} * ic * kk * block, 0.0f);
  for (std::uint32_t o = 0; o < oc; ++o)
    for (std::uint32_t i = 0; i < ic; ++i)
      for (std::size_t t = 0; t < kk; ++t) {
        const std::size_t src = transposed ? (std::size_t{i} * oc + o) * kk + t : (std::size_t{o} * ic + i) * kk + t;
        const std::size_t dst = ((std::size_t{o / block} * ic + i) * kk + t) * block + o % block;
        packed[dst] = w[src];
      }
  return packed;
}

std::vector<float> pack_bias(std::span<const float> b, std::uint32_t block) {
  std::vector<float> packed(std::size_t{div_up(b.size(), block)} * block, 0.0f);
  std::copy(b.begin(), b.end(), packed.begin());
  return packed;
}

std::vector<float> pack_uniform(const std::vector<float>& packed, std::size_t block_floats, std::size_t stride_floats) {
  const std::size_t blocks = packed.size() / block_floats;
  std::vector<float> out(blocks * stride_floats, 0.0f);
  for (std::size_t b = 0; b < blocks; ++b)
    std::copy_n(packed.begin() + std::ptrdiff_t(b * block_floats), block_floats, out.begin() + std::ptrdiff_t(b * stride_floats));
  return out;
}

std::size_t uniform_stride(const gpu::Context& ctx, std::uint32_t vecs) {
  const std::size_t a = std::max<std::size_t>(16, ctx.limits().minUniformBufferOffsetAlignment);
  return (std::size_t{vecs} * 16 + a - 1) / a * a;
}

std::uint32_t fitted_workgroup(const gpu::Context& ctx, std::size_t invocations) {
  const std::uint32_t sub = std::max(1u, ctx.info().subgroup_size);
  const std::uint32_t full = gpu::linear_workgroup(ctx).x;
  const std::size_t groups = std::max<std::size_t>(1, (invocations + full - 1) / full);
  return std::clamp(div_up(div_up(invocations, groups), sub) * sub, sub, full);
}

std::array<std::uint32_t, 3> flat_groups(const gpu::Context& ctx, std::size_t invocations, std::uint32_t width) {
  const std::size_t groups = std::max<std::size_t>(1, (invocations + width - 1) / width);
  const std::size_t x = std::min<std::size_t>(groups, ctx.limits().maxComputeWorkGroupCount[0]);
  const std::size_t y = (groups + x - 1) / x;
  if (y > ctx.limits().maxComputeWorkGroupCount[1])
    throw std::invalid_argument("cnn: " + std::to_string(invocations) + " invocations exceed the device's workgroup counts");
  return {static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), 1};
}

}  // namespace semap::cnn
