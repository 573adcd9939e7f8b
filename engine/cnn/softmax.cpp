#include "cnn/softmax.hpp"

#include <algorithm>
#include <cmath>

namespace semap::cnn {

Softmax::Softmax(gpu::Context& ctx, TensorShape shape)
    : params_{{}, {}, shape.c, shape.h, shape.w, 0u}, kernel_(ctx, kernels::cnn_softmax, gpu::image_workgroup(ctx)) {}

void Softmax::record(gpu::CommandStream& s, TensorView in, TensorView out) const {
  const std::size_t n = std::size_t{params_.c} * params_.h * params_.w;
  check_view(in, n, "softmax input");
  check_view(out, n, "softmax output");
  s.dispatch(kernel_, {in.read(), out.write()}, params_, kernel_.groups_for(params_.w, params_.h));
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

}  // namespace semap::cnn
