#include "cnn/conv2d.hpp"
#include "cnn/winograd.hpp"
#include "gpu/vk_struct.hpp"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>

namespace semap::cnn {

namespace {

// Checked before any pipeline is built: a bad block would give invalid specialised SPIR-V.
const ConvBlocking& checked(const gpu::Context& ctx, const ConvBlocking& b) {
  const std::uint32_t sub = std::max(1u, ctx.info().subgroup_size);
  if (b.pixels == 0 || b.pixels > 16) throw std::invalid_argument("cnn/conv2d: pixels per invocation must be 1..16");
  if (b.kernel != ConvKernel::broadcast && (b.channels == 0 || b.channels % 4 || b.channels > 32))
    throw std::invalid_argument("cnn/conv2d: channels per invocation must be 4, 8, ... 32");
  if (b.kernel == ConvKernel::broadcast) {
    if (!supports_broadcast(ctx)) throw std::invalid_argument("cnn/conv2d_broadcast: the device lacks subgroup ballot");
    if (b.channels == 0 || b.channels % sub || b.channels / sub > 4)
      throw std::invalid_argument("cnn/conv2d_broadcast: channels must be 1..4 subgroups");
    if (b.workgroup % sub) throw std::invalid_argument("cnn/conv2d_broadcast: workgroup must be whole subgroups");
  }
  if (b.kernel == ConvKernel::winograd)
    throw std::invalid_argument("cnn/conv2d: the Winograd blocking runs in WinogradConv, not Conv2d");
  if (b.half_weights && (b.kernel != ConvKernel::uniform || b.channels != 8))
    throw std::invalid_argument("cnn/conv2d: fp16 weights need the uniform kernel with 8 channels per invocation");
  return b;
}

// The constants of the three convolution kernels: the same meaning under the same names where
// they share one (K, STRIDE, PX, RELU, RESIDUAL), each kernel's own after that.
template <typename Id>
gpu::SpecConstants conv_shared_constants(const Id& k, const Layer& l, const ConvBlocking& b) {
  gpu::SpecConstants c;
  c.set(k.K, l.kernel).set(k.STRIDE, l.stride).set(k.PX, b.pixels);
  c.set(k.RELU, l.relu ? 1u : 0u).set(k.RESIDUAL, l.inputs.size() == 2 ? 1u : 0u);
  return c;
}

gpu::SpecConstants conv_constants(const gpu::Context& ctx, const Layer& l, const ConvBlocking& b,
                                  std::uint32_t range_vecs, std::uint32_t in_w, bool texels) {
  const std::uint32_t sub = std::max(1u, ctx.info().subgroup_size);
  // Storage buffers: stride 1 and 8+ pixels only (with 4 the 6-float span costs 3 vec4 loads,
  // measured slower on lavapipe). Texel buffers: wherever a block's row segments are 4-aligned
  // (an RGBA32F fetch gathers 4 floats per lane for about the price of one).
  const bool vec4_rows =
      b.vec4_rows && in_w % 4 == 0 && l.pad <= 4 &&
      (texels ? (b.pixels * l.stride) % 4 == 0 : l.stride == 1 && b.pixels % 4 == 0 && b.pixels >= 8);
  const auto uniform = [&](const auto& k) {
    return conv_shared_constants(k, l, b)
        .set(k.OCV, b.channels / 4)
        .set(k.VEC4_ROWS, vec4_rows ? 1u : 0u)
        .set(k.ROW_PAD, l.pad)
        .set(k.WEIGHT_VECS, range_vecs)  // of the bound range; with fp16 weights uvec4s of 8 halves
        .set(k.HALF_WEIGHTS, b.half_weights ? 1u : 0u);
  };
  switch (b.kernel) {
    case ConvKernel::broadcast: {
      const auto& k = kernels::cnn_conv2d_broadcast;
      return conv_shared_constants(k, l, b).set(k.OCG, b.channels / sub).set(k.SG, sub);
    }
    case ConvKernel::direct: {
      const auto& k = kernels::cnn_conv2d;
      return conv_shared_constants(k, l, b)
          .set(k.OCV, b.channels / 4)
          .set(k.VEC4_ROWS, vec4_rows ? 1u : 0u)
          .set(k.ROW_PAD, l.pad);
    }
    case ConvKernel::uniform:
      return texels ? uniform(kernels::cnn_conv2d_uniform_texels) : uniform(kernels::cnn_conv2d_uniform);
    case ConvKernel::winograd: break;
  }
  throw std::invalid_argument("cnn/conv2d: unknown kernel");
}

// Vec4s of one output-channel block's weights (as floats).
std::uint32_t block_vecs(const Layer& l, TensorShape in, const ConvBlocking& b) {
  return in.c * l.kernel * l.kernel * (b.channels / 4);
}

// The bytes cnn/conv2d_uniform binds per dispatch at most: the device's maxUniformBufferRange,
// capped at 64 KiB (the uniform array stays a size every compiler takes).
std::size_t uniform_range(const gpu::Context& ctx) {
  return std::min<std::size_t>(ctx.limits().maxUniformBufferRange, 65536);
}

// Pairs of floats as fp16 pairs in one 32-bit word (GLSL unpackHalf2x16 order: first in
// the low half), kept in a float vector only as a carrier of bits.
std::vector<float> pack_half(const std::vector<float>& w) {
  std::vector<float> out(w.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = std::bit_cast<float>(glm::packHalf2x16(glm::vec2(w[2 * i], w[2 * i + 1])));
  return out;
}

gpu::KernelId conv_kernel_id(ConvKernel k, bool texels) {
  switch (k) {
    case ConvKernel::direct: return kernels::cnn_conv2d;
    case ConvKernel::broadcast: return kernels::cnn_conv2d_broadcast;
    case ConvKernel::uniform:
      return texels ? gpu::KernelId(kernels::cnn_conv2d_uniform_texels) : gpu::KernelId(kernels::cnn_conv2d_uniform);
    case ConvKernel::winograd: break;
  }
  throw std::invalid_argument("cnn/conv2d: unknown kernel");
}

}  // namespace

bool supports_broadcast(const gpu::Context& ctx) {
  auto sub = gpu::vk_struct<VkPhysicalDeviceSubgroupProperties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES);
  auto props = gpu::vk_struct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
  props.pNext = &sub;
  vkGetPhysicalDeviceProperties2(ctx.physical_device(), &props);
  return (sub.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) && (sub.supportedOperations & VK_SUBGROUP_FEATURE_BALLOT_BIT) &&
         sub.subgroupSize > 0;
}

ConvBlocking choose_blocking(const gpu::Context& ctx, std::uint32_t kernel, std::uint32_t stride, TensorShape out,
                             std::uint32_t in_c) {
  ConvBlocking b;
  b.workgroup = gpu::linear_workgroup(ctx).x;
  (void)stride;
  // Register blocks measured on lavapipe (benchmarks/cnn, RESULTS.md): 8 pixels × 8 channels,
  // weights from a uniform buffer (about twice the direct kernel there); the 7×7 stem, with
  // only 3 input channels, takes all of its (up to 24) channels in one block. The broadcast
  // kernel lost everywhere on lavapipe, so it is only used on request.
  // Pixels per invocation: 8 where that divides the row, else 4 (no idle lanes at row ends
  // when the width is a multiple of 4; multiples of 4 also let stride-1 rows load as vec4s).
  b.pixels = out.w % 8 == 0 ? 8 : 4;
  b.channels = out.c <= 4 ? 4 : 8;
  if (kernel >= 7) b.channels = std::min(24u, (out.c + 3) / 4 * 4);
  const std::size_t block_bytes = std::size_t{in_c} * kernel * kernel * b.channels * 4;
  if (block_bytes <= ctx.limits().maxUniformBufferRange) b.kernel = ConvKernel::uniform;
  // Small layers (the 1/16 stage: 75 invocations per output-channel block): workgroups small
  // enough that each dispatch gives every CPU thread of lavapipe work (at least 4 groups),
  // in whole subgroups. A workgroup runs on one thread there.
  const std::uint32_t sub = std::max(1u, ctx.info().subgroup_size);
  const std::uint32_t invocations = div_up(out.w, b.pixels) * out.h;
  b.workgroup = std::clamp(div_up(div_up(invocations, 4), sub) * sub, sub, b.workgroup);
  return b;
}

ConvBlocking choose_blocking(const gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out,
                             std::uint32_t winograd_tile) {
  // Winograd where it applies and its weights fit: on lavapipe its matrix products run at the
  // rate of the uniform-weight kernel on 2.25× (F(2×2)) or 4× (F(4×4)) fewer multiply-adds,
  // and the two transforms cost a few percent of that (benchmarks/RESULTS.md, "Third round").
  if (winograd_tile != 0 && winograd_applies(layer) && std::size_t{in.c} * 32 <= ctx.limits().maxUniformBufferRange) {
    ConvBlocking b;
    b.kernel = ConvKernel::winograd;
    b.tile = winograd_tile;
    b.channels = 8;
    const std::uint32_t tiles = div_up(out.w, winograd_tile) * div_up(out.h, winograd_tile);
    // 8 tiles per invocation unless that pads a small layer; 16 where that divides a larger one
    // (64→64 at 40×30, 80 tiles: 14.8 → 12.4 ms on lavapipe, RESULTS.md "Fourth round"; at 20×15
    // the padding of 20 tiles to 32 doubled the time).
    b.pixels = tiles > 64 && tiles % 16 == 0 ? 16 : tiles % 8 == 0 || tiles > 64 ? 8 : 4;
    b.workgroup = gpu::linear_workgroup(ctx).x;
    return b;
  }
  return choose_blocking(ctx, layer.kernel, layer.stride, out, in.c);
}

Conv2d::Conv2d(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, ConvBlocking blocking)
    : blocking_(checked(ctx, blocking)),
      residual_(layer.inputs.size() == 2),
      block_bytes_(blocking.kernel == ConvKernel::uniform
                       ? uniform_stride(ctx, block_vecs(layer, in, blocking) / (blocking.half_weights ? 2 : 1))
                       : 0),
      // The texel variant reads the input and the weights (all blocks: one view) through texel
      // buffers; fp16 weights stay in the uniform-buffer kernel.
      texels_(blocking.kernel == ConvKernel::uniform && blocking.texels && !blocking.half_weights &&
              texels_fit(ctx, in.count() * 4) &&
              texels_fit(ctx, block_bytes_ * div_up(out.c, blocking.channels))),
      blocks_per_dispatch_(block_bytes_ ? static_cast<std::uint32_t>(std::clamp<std::size_t>(
                                              texels_ ? SIZE_MAX : uniform_range(ctx) / block_bytes_, 1,
                                              div_up(out.c, blocking.channels)))
                                        : 1),
      kernel_(ctx, conv_kernel_id(blocking.kernel, texels_),
              blocking.kernel == ConvKernel::uniform ? sizeof(shader::ConvBlockParams) : sizeof(shader::ConvParams),
              {blocking.workgroup, 1, 1},
              conv_constants(ctx, layer, blocking, static_cast<std::uint32_t>(blocks_per_dispatch_ * block_bytes_ / 16),
                             in.w, texels_)) {
  if (layer.op != LayerOp::conv) throw std::invalid_argument("cnn/conv2d: layer '" + layer.name + "' is not a conv");
  if (blocking.kernel == ConvKernel::uniform && block_bytes_ > ctx.limits().maxUniformBufferRange)
    throw std::invalid_argument("cnn/conv2d_uniform: layer '" + layer.name + "' has " + std::to_string(block_bytes_) +
                                " bytes of weights per block, over maxUniformBufferRange");
  auto packed = pack_weights(layer.weights, out.c, in.c, layer.kernel, blocking.channels, false);
  if (blocking.half_weights) packed = pack_half(packed);
  if (block_bytes_) {
    packed = pack_uniform(packed, std::size_t{block_vecs(layer, in, blocking)} * 4 / (blocking.half_weights ? 2 : 1),
                          block_bytes_ / 4);
    // Zero blocks after the last, so that every dispatch binds a whole range.
    const std::size_t blocks = div_up(out.c, blocking.channels);
    packed.resize(std::size_t{div_up(blocks, blocks_per_dispatch_)} * blocks_per_dispatch_ * block_bytes_ / 4, 0.0f);
  }
  weights_ = upload_floats(ctx, packed, layer.name + " weights");
  bias_ = upload_floats(ctx, pack_bias(layer.bias, blocking.channels), layer.name + " bias");
  params_ = {in.c, in.h, in.w, layer.pad, out.c, out.h, out.w, div_up(out.c, blocking.channels)};
  kernel_size_ = layer.kernel;
}

void Conv2d::record(gpu::CommandStream& s, TensorView in, TensorView out, TensorView residual) const {
  const std::size_t in_count = std::size_t{params_.in_c} * params_.in_h * params_.in_w;
  const std::size_t out_count = std::size_t{params_.out_c} * params_.out_h * params_.out_w;
  check_view(in, in_count, "conv2d input");
  check_view(out, out_count, "conv2d output");
  if (in.offset % 16) throw std::invalid_argument("cnn/conv2d: input view not 16-byte aligned");
  if (residual_) check_view(residual, out_count, "conv2d residual");
  const TensorView res = residual_ ? residual : in;  // bound but unread without a residual
  const std::uint32_t blocks = div_up(params_.out_w, blocking_.pixels) * params_.out_h;
  const std::uint32_t groups = div_up(blocks, blocking_.workgroup);
  // Compulsory traffic of one dispatch: the input tensor, its weights, the output channels it
  // writes (and reads as residual); 2 flops per multiply-add.
  const double taps = double(params_.in_c) * kernel_size_ * kernel_size_;
  const double plane = double(params_.out_h) * params_.out_w;
  const double weight_bytes = double(params_.out_c) * taps * (blocking_.half_weights ? 2 : 4);
  auto annotate = [&](double channels) {
    s.annotate({.read_bytes = double(in_count) * 4 + weight_bytes * channels / params_.out_c +
                              (residual_ ? plane * channels * 4 : 0),
                .written_bytes = plane * channels * 4,
                .flops = 2 * plane * channels * taps,
                .flops_known = true});
  };
  if (!block_bytes_) {
    annotate(params_.out_c);
    const gpu::BufferUse uses[] = {in.read(), gpu::reads(weights_), gpu::reads(bias_), res.read(), out.write()};
    s.dispatch(kernel_, uses, &params_, sizeof(params_), {groups, params_.oc_blocks, 1});
    return;
  }
  // blocks_per_dispatch_ blocks per dispatch, one per workgroup row, from one uniform range.
  const std::size_t range = std::size_t{blocks_per_dispatch_} * block_bytes_;
  for (std::uint32_t b = 0; b < params_.oc_blocks; b += blocks_per_dispatch_) {
    const std::uint32_t n = std::min(blocks_per_dispatch_, params_.oc_blocks - b);
    const shader::ConvBlockParams push = block_params(params_, b, static_cast<std::uint32_t>(block_bytes_ / 16));
    annotate(std::min<double>(double(n) * blocking_.channels, double(params_.out_c) - double(b) * blocking_.channels));
    const gpu::BufferUse weights = texels_ ? gpu::reads_texels(weights_, VK_FORMAT_R32G32B32A32_SFLOAT, b * block_bytes_, range)
                                           : gpu::reads(weights_, b * block_bytes_, range);
    const gpu::BufferUse uses[] = {read_floats(in, texels_), weights,     gpu::reads(bias_),
                                   res.read(),               out.write(), read_vec4s(in, texels_)};
    s.dispatch(kernel_, uses, &push, sizeof(push), {groups, n, 1});
  }
}

std::uint32_t Conv2d::dispatches() const {
  return block_bytes_ ? div_up(params_.oc_blocks, blocks_per_dispatch_) : 1;
}

std::vector<float> conv2d_cpu(std::span<const float> in, TensorShape is, const Layer& l, TensorShape os,
                              std::span<const float> residual) {
  std::vector<float> out(os.count());
  const int k = int(l.kernel);
  for (std::uint32_t o = 0; o < os.c; ++o)
    for (std::uint32_t y = 0; y < os.h; ++y)
      for (std::uint32_t x = 0; x < os.w; ++x) {
        double acc = l.bias[o];
        for (std::uint32_t i = 0; i < is.c; ++i)
          for (int ky = 0; ky < k; ++ky) {
            const int iy = int(y * l.stride) - int(l.pad) + ky;
            if (iy < 0 || iy >= int(is.h)) continue;
            for (int kx = 0; kx < k; ++kx) {
              const int ix = int(x * l.stride) - int(l.pad) + kx;
              if (ix < 0 || ix >= int(is.w)) continue;
              acc += double(in[(std::size_t{i} * is.h + iy) * is.w + ix]) *
                     l.weights[((std::size_t{o} * is.c + i) * k + ky) * k + kx];
            }
          }
        const std::size_t oi = (std::size_t{o} * os.h + y) * os.w + x;
        if (!residual.empty()) acc += residual[oi];
        out[oi] = float(l.relu ? std::max(acc, 0.0) : acc);
      }
  return out;
}

}  // namespace semap::cnn
