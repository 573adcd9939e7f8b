#include "cnn/conv_transpose.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace semap::cnn {

namespace {

// Same-phase outputs per invocation of cnn/conv_transpose.
constexpr std::uint32_t kTransposePixels = 4;

// Workgroups fitted to one phase's invocations (layer_support.hpp): the network's 128→64
// up-sampling has 75 invocations per phase, which 64-wide groups ran in two groups 59 % full.
std::uint32_t transpose_workgroup(const gpu::Context& ctx, TensorShape out, std::uint32_t stride) {
  return fitted_workgroup(ctx, std::size_t{div_up(div_up(out.w, stride), kTransposePixels)} * div_up(out.h, stride));
}

gpu::SpecConstants transpose_constants(const Layer& l, TensorShape in, bool uniform, bool texels) {
  const auto shared = [&](const auto& k) {
    return gpu::SpecConstants()
        .set(k.K, l.kernel)
        .set(k.STRIDE, l.stride)
        .set(k.OCV, 2u)
        .set(k.RELU, l.relu ? 1u : 0u)
        .set(k.PX, kTransposePixels);
  };
  if (!uniform) return shared(kernels::cnn_conv_transpose);
  const auto with_weights = [&](const auto& k) { return shared(k).set(k.WEIGHT_VECS, in.c * l.kernel * l.kernel * 2); };
  return texels ? with_weights(kernels::cnn_conv_transpose_uniform_texels)
                : with_weights(kernels::cnn_conv_transpose_uniform);
}

}  // namespace

ConvTranspose::ConvTranspose(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out, bool texels)
    : stride_(layer.stride),
      block_bytes_(std::size_t{in.c} * layer.kernel * layer.kernel * 8 * 4 <= ctx.limits().maxUniformBufferRange
                       ? uniform_stride(ctx, in.c * layer.kernel * layer.kernel * 2)
                       : 0),
      // Texels: the input and every block's weights (one view) through texel buffers.
      texels_(block_bytes_ != 0 && texels && texels_fit(ctx, in.count() * 4) &&
              texels_fit(ctx, block_bytes_ * div_up(out.c, 8))),
      kernel_(ctx,
              !block_bytes_ ? gpu::KernelId(kernels::cnn_conv_transpose)
              : texels_     ? gpu::KernelId(kernels::cnn_conv_transpose_uniform_texels)
                            : gpu::KernelId(kernels::cnn_conv_transpose_uniform),
              block_bytes_ ? sizeof(shader::ConvBlockParams) : sizeof(shader::ConvParams),
              {transpose_workgroup(ctx, out, layer.stride), 1, 1},
              transpose_constants(layer, in, block_bytes_ != 0, texels_)) {
  if (layer.op != LayerOp::conv_transpose)
    throw std::invalid_argument("cnn/conv_transpose: layer '" + layer.name + "' is not a transposed conv");
  auto packed = pack_weights(layer.weights, out.c, in.c, layer.kernel, 8, true);
  if (block_bytes_) packed = pack_uniform(packed, std::size_t{in.c} * layer.kernel * layer.kernel * 8, block_bytes_ / 4);
  weights_ = upload_floats(ctx, packed, layer.name + " weights");
  bias_ = upload_floats(ctx, pack_bias(layer.bias, 8), layer.name + " bias");
  params_ = {in.c, in.h, in.w, layer.pad, out.c, out.h, out.w, div_up(out.c, 8)};
  kernel_size_ = layer.kernel;
}

void ConvTranspose::record(gpu::CommandStream& s, TensorView in, TensorView out) const {
  check_view(in, std::size_t{params_.in_c} * params_.in_h * params_.in_w, "conv_transpose input");
  check_view(out, std::size_t{params_.out_c} * params_.out_h * params_.out_w, "conv_transpose output");
  // x: pixel blocks of the rows of one output phase; z: the stride² phases (see the shader).
  const std::size_t blocks = div_up(div_up(params_.out_w, stride_), kTransposePixels);
  const std::uint32_t groups = div_up(blocks * div_up(params_.out_h, stride_), kernel_.workgroup().x);
  const std::uint32_t phases = stride_ * stride_;
  // Compulsory traffic: the input, the weights, the output channels written; each output
  // gathers in_c · (k / stride)² taps (2 flops each).
  const double plane = double(params_.out_h) * params_.out_w;
  const double taps = double(params_.in_c) * kernel_size_ * kernel_size_ / (double(stride_) * stride_);
  const double in_bytes = double(params_.in_c) * params_.in_h * params_.in_w * 4;
  auto annotate = [&](double channels) {
    s.annotate({.read_bytes = in_bytes + channels * params_.in_c * kernel_size_ * kernel_size_ * 4,
                .written_bytes = plane * channels * 4,
                .flops = 2 * plane * channels * taps,
                .flops_known = true});
  };
  if (!block_bytes_) {
    annotate(params_.out_c);
    const gpu::BufferUse uses[] = {in.read(), gpu::reads(weights_), gpu::reads(bias_), out.write()};
    s.dispatch(kernel_, uses, &params_, sizeof(params_), {groups, params_.oc_blocks, phases});
    return;
  }
  if (texels_) {
    // Every block in one dispatch, workgroup row y doing block y, its weights from one view.
    annotate(params_.out_c);
    const shader::ConvBlockParams push = block_params(params_, 0, static_cast<std::uint32_t>(block_bytes_ / 16));
    const gpu::BufferUse uses[] = {
        read_floats(in, true),
        gpu::reads_texels(weights_, VK_FORMAT_R32G32B32A32_SFLOAT, 0, block_bytes_ * params_.oc_blocks),
        gpu::reads(bias_), out.write()};
    s.dispatch(kernel_, uses, &push, sizeof(push), {groups, params_.oc_blocks, phases});
    return;
  }
  for (std::uint32_t b = 0; b < params_.oc_blocks; ++b) {
    const shader::ConvBlockParams push = block_params(params_, b);
    annotate(std::min<double>(8, double(params_.out_c) - double(b) * 8));
    const gpu::BufferUse uses[] = {read_floats(in, texels_), gpu::reads(weights_, b * block_bytes_, block_bytes_),
                                   gpu::reads(bias_), out.write()};
    s.dispatch(kernel_, uses, &push, sizeof(push), {groups, 1, phases});
  }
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

}  // namespace semap::cnn
