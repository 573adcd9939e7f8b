#include "cnn/argmax.hpp"

namespace semap::cnn {

Argmax::Argmax(gpu::Context& ctx, TensorShape shape)
    : params_{{}, {}, shape.c, shape.h, shape.w, 0u}, kernel_(ctx, kernels::cnn_argmax, gpu::image_workgroup(ctx)) {}

void Argmax::record(gpu::CommandStream& s, TensorView scores, TensorView labels) const {
  check_view(scores, std::size_t{params_.c} * params_.h * params_.w, "argmax scores");
  check_view(labels, std::size_t{params_.h} * params_.w, "argmax labels");
  s.dispatch(kernel_, {scores.read(), labels.write()}, params_, kernel_.groups_for(params_.w, params_.h));
}

std::vector<std::uint32_t> argmax_cpu(std::span<const float> scores, TensorShape s) {
  const std::size_t plane = std::size_t{s.h} * s.w;
  std::vector<std::uint32_t> labels(plane, 0);
  for (std::size_t p = 0; p < plane; ++p)
    for (std::uint32_t c = 1; c < s.c; ++c)
      if (scores[c * plane + p] > scores[labels[p] * plane + p]) labels[p] = c;
  return labels;
}

}  // namespace semap::cnn
