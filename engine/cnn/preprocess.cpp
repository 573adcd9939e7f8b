#include "cnn/preprocess.hpp"

namespace semap::cnn {

Preprocess::Preprocess(gpu::Context& ctx, std::uint32_t width, std::uint32_t height)
    : kernel_(ctx, kernels::cnn_preprocess, gpu::image_workgroup(ctx)) {
  const glm::vec3 mean = shader::imagenet_mean(), sd = shader::imagenet_std();
  params_ = {glm::vec4(mean, 0.0f), glm::vec4(1.0f / sd, 0.0f), 3u, height, width, 0u};
}

void Preprocess::record(gpu::CommandStream& s, TensorView rgb8, TensorView out) const {
  const std::size_t pixels = std::size_t{params_.w} * params_.h;
  check_view(rgb8, div_up(pixels * 3, 4), "preprocess rgb8");
  check_view(out, 3 * pixels, "preprocess output");
  s.dispatch(kernel_, {rgb8.read(), out.write()}, params_, kernel_.groups_for(params_.w, params_.h));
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
