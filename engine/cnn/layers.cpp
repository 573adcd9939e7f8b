#include "cnn/layers.hpp"
#include "gpu/vk_struct.hpp"

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace semap::cnn {
namespace {

std::uint32_t div_up(std::size_t a, std::size_t b) { return static_cast<std::uint32_t>((a + b - 1) / b); }

void check(const TensorView& v, std::size_t floats, const char* what) {
  if (!v.buffer) throw std::invalid_argument(std::string("cnn: ") + what + " has no buffer");
  v.buffer->check_range(v.offset, floats * 4, what);
  if (v.bytes && v.bytes < floats * 4) throw std::invalid_argument(std::string("cnn: ") + what + " view too small");
}


gpu::TypedBuffer<float> upload(gpu::Context& ctx, const std::vector<float>& values, std::string name) {
  gpu::TypedBuffer<float> b(ctx, values.size(), std::move(name));
  b.upload(values);
  return b;
}

}  // namespace

// Same-phase outputs per invocation of cnn/conv_transpose.
constexpr std::uint32_t kTransposePixels = 4;

TensorView whole(gpu::Buffer& b) { return {&b, 0, b.bytes()}; }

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
  return b;
}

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
                                  std::uint32_t in_vecs, std::uint32_t in_w) {
  const std::uint32_t sub = std::max(1u, ctx.info().subgroup_size);
  // Only for 8+ pixels: with 4 the 6-float span costs 3 vec4 loads (measured slower on lavapipe).
  const bool vec4_rows = b.vec4_rows && l.stride == 1 && in_w % 4 == 0 && b.pixels % 4 == 0 && b.pixels >= 8 && l.pad <= 4;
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
    case ConvKernel::uniform: {
      const auto& k = kernels::cnn_conv2d_uniform;
      return conv_shared_constants(k, l, b)
          .set(k.OCV, b.channels / 4)
          .set(k.VEC4_ROWS, vec4_rows ? 1u : 0u)
          .set(k.ROW_PAD, l.pad)
          .set(k.WEIGHT_VECS, b.half_weights ? in_vecs / 2 : in_vecs)  // uvec4s of 8 halves with fp16 weights
          .set(k.HALF_WEIGHTS, b.half_weights ? 1u : 0u);
    }
  }
  throw std::invalid_argument("cnn/conv2d: unknown kernel");
}

// Vec4s of one output-channel block's weights (what cnn/conv2d_uniform binds per dispatch).
std::uint32_t block_vecs(const Layer& l, TensorShape in, const ConvBlocking& b) {
  return in.c * l.kernel * l.kernel * (b.channels / 4);
}

// Pairs of floats as fp16 pairs in one 32-bit word (GLSL unpackHalf2x16 order: first in
// the low half), kept in a float vector only as a carrier of bits.
std::vector<float> pack_half(const std::vector<float>& w) {
  std::vector<float> out(w.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = std::bit_cast<float>(glm::packHalf2x16(glm::vec2(w[2 * i], w[2 * i + 1])));
  return out;
}

// The direct layout, with every block's weights starting at a uniform-buffer offset.
std::vector<float> pack_uniform(const std::vector<float>& packed, std::size_t block_floats, std::size_t stride_floats) {
  const std::size_t blocks = packed.size() / block_floats;
  std::vector<float> out(blocks * stride_floats, 0.0f);
  for (std::size_t b = 0; b < blocks; ++b)
    std::copy_n(packed.begin() + std::ptrdiff_t(b * block_floats), block_floats, out.begin() + std::ptrdiff_t(b * stride_floats));
  return out;
}

gpu::KernelId conv_kernel_id(ConvKernel k) {
  switch (k) {
    case ConvKernel::direct: return kernels::cnn_conv2d;
    case ConvKernel::broadcast: return kernels::cnn_conv2d_broadcast;
    case ConvKernel::uniform: return kernels::cnn_conv2d_uniform;
  }
  throw std::invalid_argument("cnn/conv2d: unknown kernel");
}

std::size_t uniform_stride(const gpu::Context& ctx, std::uint32_t vecs) {
  const std::size_t a = std::max<std::size_t>(16, ctx.limits().minUniformBufferOffsetAlignment);
  return (std::size_t{vecs} * 16 + a - 1) / a * a;
}

gpu::SpecConstants transpose_constants(const Layer& l, TensorShape in, bool uniform) {
  const auto shared = [&](const auto& k) {
    return gpu::SpecConstants()
        .set(k.K, l.kernel)
        .set(k.STRIDE, l.stride)
        .set(k.OCV, 2u)
        .set(k.RELU, l.relu ? 1u : 0u)
        .set(k.PX, kTransposePixels);
  };
  if (!uniform) return shared(kernels::cnn_conv_transpose);
  const auto& k = kernels::cnn_conv_transpose_uniform;
  return shared(k).set(k.WEIGHT_VECS, in.c * l.kernel * l.kernel * 2);
}

}  // namespace

Conv2d::Conv2d(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, ConvBlocking blocking)
    : blocking_(checked(ctx, blocking)),
      residual_(layer.inputs.size() == 2),
      block_bytes_(blocking.kernel == ConvKernel::uniform
                       ? uniform_stride(ctx, block_vecs(layer, in, blocking) / (blocking.half_weights ? 2 : 1))
                       : 0),
      kernel_(ctx, conv_kernel_id(blocking.kernel),
              blocking.kernel == ConvKernel::uniform ? sizeof(shader::ConvBlockParams) : sizeof(shader::ConvParams),
              {blocking.workgroup, 1, 1}, conv_constants(ctx, layer, blocking, block_vecs(layer, in, blocking), in.w)) {
  if (layer.op != LayerOp::conv) throw std::invalid_argument("cnn/conv2d: layer '" + layer.name + "' is not a conv");
  if (blocking.kernel == ConvKernel::uniform && block_bytes_ > ctx.limits().maxUniformBufferRange)
    throw std::invalid_argument("cnn/conv2d_uniform: layer '" + layer.name + "' has " + std::to_string(block_bytes_) +
                                " bytes of weights per block, over maxUniformBufferRange");
  auto packed = pack_weights(layer.weights, out.c, in.c, layer.kernel, blocking.channels, false);
  if (blocking.half_weights) packed = pack_half(packed);
  if (block_bytes_)
    packed = pack_uniform(packed, std::size_t{block_vecs(layer, in, blocking)} * 4 / (blocking.half_weights ? 2 : 1),
                          block_bytes_ / 4);
  weights_ = upload(ctx, packed, layer.name + " weights");
  bias_ = upload(ctx, pack_bias(layer.bias, blocking.channels), layer.name + " bias");
  params_ = {in.c, in.h, in.w, layer.pad, out.c, out.h, out.w, div_up(out.c, blocking.channels)};
}

void Conv2d::record(gpu::CommandStream& s, TensorView in, TensorView out, TensorView residual) const {
  const std::size_t in_count = std::size_t{params_.in_c} * params_.in_h * params_.in_w;
  const std::size_t out_count = std::size_t{params_.out_c} * params_.out_h * params_.out_w;
  check(in, in_count, "conv2d input");
  check(out, out_count, "conv2d output");
  if (in.offset % 16) throw std::invalid_argument("cnn/conv2d: input view not 16-byte aligned");
  if (residual_) check(residual, out_count, "conv2d residual");
  const TensorView res = residual_ ? residual : in;  // bound but unread without a residual
  const std::uint32_t blocks = div_up(params_.out_w, blocking_.pixels) * params_.out_h;
  const std::uint32_t groups = div_up(blocks, blocking_.workgroup);
  if (!block_bytes_) {
    const gpu::BufferUse uses[] = {in.read(), gpu::reads(weights_), gpu::reads(bias_), res.read(), out.write()};
    s.dispatch(kernel_, uses, &params_, sizeof(params_), {groups, params_.oc_blocks, 1});
    return;
  }
  for (std::uint32_t b = 0; b < params_.oc_blocks; ++b) {
    const shader::ConvBlockParams push{.conv = params_,
                                       .block = b,
                                       .pad0 = 0u,
                                       .pad1 = 0u,
                                       .pad2 = 0u};
    const gpu::BufferUse uses[] = {in.read(), gpu::reads(weights_, b * block_bytes_, block_bytes_), gpu::reads(bias_),
                                   res.read(), out.write()};
    s.dispatch(kernel_, uses, &push, sizeof(push), {groups, 1, 1});
  }
}

ConvTranspose::ConvTranspose(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out)
    : stride_(layer.stride),
      block_bytes_(std::size_t{in.c} * layer.kernel * layer.kernel * 8 * 4 <= ctx.limits().maxUniformBufferRange
                       ? uniform_stride(ctx, in.c * layer.kernel * layer.kernel * 2)
                       : 0),
      kernel_(ctx, block_bytes_ ? gpu::KernelId(kernels::cnn_conv_transpose_uniform) : gpu::KernelId(kernels::cnn_conv_transpose),
              block_bytes_ ? sizeof(shader::ConvBlockParams) : sizeof(shader::ConvParams),
              {gpu::linear_workgroup(ctx).x, 1, 1}, transpose_constants(layer, in, block_bytes_ != 0)) {
  if (layer.op != LayerOp::conv_transpose)
    throw std::invalid_argument("cnn/conv_transpose: layer '" + layer.name + "' is not a transposed conv");
  auto packed = pack_weights(layer.weights, out.c, in.c, layer.kernel, 8, true);
  if (block_bytes_) packed = pack_uniform(packed, std::size_t{in.c} * layer.kernel * layer.kernel * 8, block_bytes_ / 4);
  weights_ = upload(ctx, packed, layer.name + " weights");
  bias_ = upload(ctx, pack_bias(layer.bias, 8), layer.name + " bias");
  params_ = {in.c, in.h, in.w, layer.pad, out.c, out.h, out.w, div_up(out.c, 8)};
}

void ConvTranspose::record(gpu::CommandStream& s, TensorView in, TensorView out) const {
  check(in, std::size_t{params_.in_c} * params_.in_h * params_.in_w, "conv_transpose input");
  check(out, std::size_t{params_.out_c} * params_.out_h * params_.out_w, "conv_transpose output");
  const std::size_t blocks = div_up(div_up(params_.out_w, stride_), kTransposePixels);
  const std::uint32_t groups = div_up(blocks * stride_ * params_.out_h, kernel_.workgroup().x);
  if (!block_bytes_) {
    const gpu::BufferUse uses[] = {in.read(), gpu::reads(weights_), gpu::reads(bias_), out.write()};
    s.dispatch(kernel_, uses, &params_, sizeof(params_), {groups, params_.oc_blocks, 1});
    return;
  }
  for (std::uint32_t b = 0; b < params_.oc_blocks; ++b) {
    const shader::ConvBlockParams push{.conv = params_,
                                       .block = b,
                                       .pad0 = 0u,
                                       .pad1 = 0u,
                                       .pad2 = 0u};
    const gpu::BufferUse uses[] = {in.read(), gpu::reads(weights_, b * block_bytes_, block_bytes_), gpu::reads(bias_),
                                   out.write()};
    s.dispatch(kernel_, uses, &push, sizeof(push), {groups, 1, 1});
  }
}

MaxPool::MaxPool(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out)
    : params_{in.c, in.h, in.w, layer.pad, out.h, out.w, layer.kernel, layer.stride},
      kernel_(ctx, kernels::cnn_max_pool, gpu::image_workgroup(ctx)) {}

void MaxPool::record(gpu::CommandStream& s, TensorView in, TensorView out) const {
  check(in, std::size_t{params_.c} * params_.in_h * params_.in_w, "max_pool input");
  check(out, std::size_t{params_.c} * params_.out_h * params_.out_w, "max_pool output");
  s.dispatch(kernel_, {in.read(), out.write()}, params_, kernel_.groups_for(params_.out_w, params_.out_h, params_.c));
}

Eltwise::Eltwise(gpu::Context& ctx, std::size_t count, bool add, bool relu)
    : params_{static_cast<std::uint32_t>(count), add ? 1u : 0u, relu ? 1u : 0u, 0u},
      kernel_(ctx, kernels::cnn_eltwise, gpu::linear_workgroup(ctx)) {}

void Eltwise::record(gpu::CommandStream& s, TensorView a, TensorView b, TensorView out) const {
  check(a, params_.count, "eltwise a");
  check(out, params_.count, "eltwise output");
  if (params_.add) check(b, params_.count, "eltwise b");
  const TensorView bb = params_.add ? b : a;
  s.dispatch(kernel_, {a.read(), bb.read(), out.write()}, params_,
             {std::min(div_up(params_.count, kernel_.workgroup().x), 4096u), 1, 1});
}

Softmax::Softmax(gpu::Context& ctx, TensorShape shape)
    : params_{{}, {}, shape.c, shape.h, shape.w, 0u}, kernel_(ctx, kernels::cnn_softmax, gpu::image_workgroup(ctx)) {}

void Softmax::record(gpu::CommandStream& s, TensorView in, TensorView out) const {
  const std::size_t n = std::size_t{params_.c} * params_.h * params_.w;
  check(in, n, "softmax input");
  check(out, n, "softmax output");
  s.dispatch(kernel_, {in.read(), out.write()}, params_, kernel_.groups_for(params_.w, params_.h));
}

Argmax::Argmax(gpu::Context& ctx, TensorShape shape)
    : params_{{}, {}, shape.c, shape.h, shape.w, 0u}, kernel_(ctx, kernels::cnn_argmax, gpu::image_workgroup(ctx)) {}

void Argmax::record(gpu::CommandStream& s, TensorView scores, TensorView labels) const {
  check(scores, std::size_t{params_.c} * params_.h * params_.w, "argmax scores");
  check(labels, std::size_t{params_.h} * params_.w, "argmax labels");
  s.dispatch(kernel_, {scores.read(), labels.write()}, params_, kernel_.groups_for(params_.w, params_.h));
}

Preprocess::Preprocess(gpu::Context& ctx, std::uint32_t width, std::uint32_t height)
    : kernel_(ctx, kernels::cnn_preprocess, gpu::image_workgroup(ctx)) {
  const glm::vec3 mean = shader::imagenet_mean(), sd = shader::imagenet_std();
  params_ = {glm::vec4(mean, 0.0f), glm::vec4(1.0f / sd, 0.0f), 3u, height, width, 0u};
}

void Preprocess::record(gpu::CommandStream& s, TensorView rgb8, TensorView out) const {
  const std::size_t pixels = std::size_t{params_.w} * params_.h;
  check(rgb8, div_up(pixels * 3, 4), "preprocess rgb8");
  check(out, 3 * pixels, "preprocess output");
  s.dispatch(kernel_, {rgb8.read(), out.write()}, params_, kernel_.groups_for(params_.w, params_.h));
}

// ---- CPU references ----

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

std::vector<float> conv_transpose_cpu(std::span<const float> in, TensorShape is, const Layer& l, TensorShape os) {
  // Scatter form (the definition), independent of the kernel's gather.
  std::vector<double> acc(os.count());
  for (std::uint32_t o = 0; o < os.c; ++o)
    for (std::size_t p = 0; p < std::size_t{os.h} * os.w; ++p) acc[o * std::size_t{os.h} * os.w + p] = l.bias[o];
  const int k = int(l.kernel);
  for (std::uint32_t i = 0; i < is.c; ++i)
    for (std::uint32_t y = 0; y < is.h; ++y)
      for (std::uint32_t x = 0; x < is.w; ++x) {
        const double v = in[(std::size_t{i} * is.h + y) * is.w + x];
        for (std::uint32_t o = 0; o < os.c; ++o)
          for (int ky = 0; ky < k; ++ky) {
            const int oy = int(y * l.stride) - int(l.pad) + ky;
            if (oy < 0 || oy >= int(os.h)) continue;
            for (int kx = 0; kx < k; ++kx) {
              const int ox = int(x * l.stride) - int(l.pad) + kx;
              if (ox < 0 || ox >= int(os.w)) continue;
              acc[(std::size_t{o} * os.h + oy) * os.w + ox] +=
                  v * l.weights[((std::size_t{i} * os.c + o) * k + ky) * k + kx];
            }
          }
      }
  std::vector<float> out(acc.size());
  for (std::size_t j = 0; j < acc.size(); ++j) out[j] = float(l.relu ? std::max(acc[j], 0.0) : acc[j]);
  return out;
}

std::vector<float> max_pool_cpu(std::span<const float> in, TensorShape is, const Layer& l, TensorShape os) {
  std::vector<float> out(os.count());
  for (std::uint32_t c = 0; c < os.c; ++c)
    for (std::uint32_t y = 0; y < os.h; ++y)
      for (std::uint32_t x = 0; x < os.w; ++x) {
        float m = -std::numeric_limits<float>::infinity();
        for (std::uint32_t dy = 0; dy < l.kernel; ++dy)
          for (std::uint32_t dx = 0; dx < l.kernel; ++dx) {
            const int iy = int(y * l.stride + dy) - int(l.pad), ix = int(x * l.stride + dx) - int(l.pad);
            if (iy >= 0 && iy < int(is.h) && ix >= 0 && ix < int(is.w))
              m = std::max(m, in[(std::size_t{c} * is.h + iy) * is.w + ix]);
          }
        out[(std::size_t{c} * os.h + y) * os.w + x] = m;
      }
  return out;
}

std::vector<float> eltwise_cpu(std::span<const float> a, std::span<const float> b, bool add, bool relu) {
  std::vector<float> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    float v = add ? a[i] + b[i] : a[i];
    out[i] = relu ? std::max(v, 0.0f) : v;
  }
  return out;
}

std::vector<float> softmax_cpu(std::span<const float> in, TensorShape s) {
  std::vector<float> out(in.size());
  const std::size_t plane = std::size_t{s.h} * s.w;
  for (std::size_t p = 0; p < plane; ++p) {
    double m = -1e300, sum = 0;
    for (std::uint32_t c = 0; c < s.c; ++c) m = std::max(m, double(in[c * plane + p]));
    for (std::uint32_t c = 0; c < s.c; ++c) sum += std::exp(double(in[c * plane + p]) - m);
    for (std::uint32_t c = 0; c < s.c; ++c) out[c * plane + p] = float(std::exp(double(in[c * plane + p]) - m) / sum);
  }
  return out;
}

std::vector<std::uint32_t> argmax_cpu(std::span<const float> scores, TensorShape s) {
  const std::size_t plane = std::size_t{s.h} * s.w;
  std::vector<std::uint32_t> labels(plane, 0);
  for (std::size_t p = 0; p < plane; ++p)
    for (std::uint32_t c = 1; c < s.c; ++c)
      if (scores[c * plane + p] > scores[labels[p] * plane + p]) labels[p] = c;
  return labels;
}

std::vector<float> preprocess_cpu(std::span<const std::uint8_t> rgb8, std::uint32_t width, std::uint32_t height) {
  const std::size_t plane = std::size_t{width} * height;
  const glm::vec3 mean = shader::imagenet_mean(), sd = shader::imagenet_std();
  std::vector<float> out(3 * plane);
  for (std::size_t p = 0; p < plane; ++p)
    for (int c = 0; c < 3; ++c) out[c * plane + p] = shader::normalize_channel(rgb8[3 * p + c], mean[c], 1.0f / sd[c]);
  return out;
}

}  // namespace semap::cnn
