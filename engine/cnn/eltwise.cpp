#include "cnn/eltwise.hpp"

#include <algorithm>
#include <stdexcept>

namespace semap::cnn {

Eltwise::Eltwise(gpu::Context& ctx, std::size_t count, bool add, bool relu, bool texels)
    : params_{static_cast<std::uint32_t>(count), add ? 1u : 0u, relu ? 1u : 0u, 0u},
      texels_(texels && count % 4 == 0 && texels_fit(ctx, count * 4)),
      kernel_(ctx, texels_ ? gpu::KernelId(kernels::cnn_eltwise_texels) : gpu::KernelId(kernels::cnn_eltwise),
              gpu::linear_workgroup(ctx)) {}

void Eltwise::record(gpu::CommandStream& s, TensorView a, TensorView b, TensorView out) const {
  check_view(a, params_.count, "eltwise a");
  check_view(out, params_.count, "eltwise output");
  if (params_.add) check_view(b, params_.count, "eltwise b");
  const TensorView bb = params_.add ? b : a;
  if (texels_ && (a.offset % 16 || bb.offset % 16 || out.offset % 16))
    throw std::invalid_argument("cnn/eltwise_texels: views must be 16-byte aligned");
  const std::uint32_t steps = texels_ ? params_.count / 4 : params_.count;
  // Compulsory traffic: a (and b) read once, the output written; an add and a max per value.
  const double n = params_.count;
  s.annotate({.read_bytes = n * 4 * (params_.add ? 2 : 1),
              .written_bytes = n * 4,
              .flops = n * ((params_.add ? 1 : 0) + (params_.relu ? 1 : 0)),
              .flops_known = true});
  s.dispatch(kernel_, {read_vec4s(a, texels_), read_vec4s(bb, texels_), out.write()}, params_,
             {std::min(div_up(steps, kernel_.workgroup().x), 4096u), 1, 1});
}

std::vector<float> eltwise_cpu(std::span<const float> a, std::span<const float> b, bool add, bool relu) {
  std::vector<float> out(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    float v = add ? a[i] + b[i] : a[i];
    out[i] = relu ? std::max(v, 0.0f) : v;
  }
  return out;
}

}  // namespace semap::cnn
