#include "cnn/eltwise.hpp"

#include <algorithm>

namespace semap::cnn {

Eltwise::Eltwise(gpu::Context& ctx, std::size_t count, bool add, bool relu)
    : params_{static_cast<std::uint32_t>(count), add ? 1u : 0u, relu ? 1u : 0u, 0u},
      kernel_(ctx, kernels::cnn_eltwise, gpu::linear_workgroup(ctx)) {}

void Eltwise::record(gpu::CommandStream& s, TensorView a, TensorView b, TensorView out) const {
  check_view(a, params_.count, "eltwise a");
  check_view(out, params_.count, "eltwise output");
  if (params_.add) check_view(b, params_.count, "eltwise b");
  const TensorView bb = params_.add ? b : a;
  s.dispatch(kernel_, {a.read(), bb.read(), out.write()}, params_,
             {std::min(div_up(params_.count, kernel_.workgroup().x), 4096u), 1, 1});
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
