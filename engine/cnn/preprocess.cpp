#include "cnn/preprocess.hpp"

#include <algorithm>

namespace semap::cnn {

Preprocess::Preprocess(gpu::Context& ctx, std::uint32_t width, std::uint32_t height, bool texels)
    : texels_(texels && texels_fit(ctx, std::size_t{width} * height * 3 + 3)),
      kernel_(ctx, texels_ ? gpu::KernelId(kernels::cnn_preprocess_texels) : gpu::KernelId(kernels::cnn_preprocess),
              gpu::linear_workgroup(ctx)) {
  const glm::vec3 mean = shader::imagenet_mean(), sd = shader::imagenet_std();
  params_ = {glm::vec4(mean, 0.0f), glm::vec4(1.0f / sd, 0.0f), 3u, height, width, 0u};
}

void Preprocess::record(gpu::CommandStream& s, TensorView rgb8, TensorView out) const {
  const std::size_t pixels = std::size_t{params_.w} * params_.h;
  const std::size_t words = div_up(pixels * 3, 4);
  check_view(rgb8, words, "preprocess rgb8");
  check_view(out, 3 * pixels, "preprocess output");
  // The bytes once, 3 floats written per pixel, a subtract and a multiply per value.
  s.annotate({.read_bytes = double(pixels) * 3, .written_bytes = double(pixels) * 12, .flops = double(pixels) * 6,
              .flops_known = true});
  const gpu::BufferUse in = texels_ ? gpu::reads_texels(*rgb8.buffer, VK_FORMAT_R32_UINT, rgb8.offset, words * 4)
                                    : rgb8.read();
  // Quads of pixels over a 2-D grid of groups (rows of gx groups: a 4096² image has more quads
  // than one dimension's group limit holds).
  const std::uint32_t groups = div_up(div_up(pixels, 4), kernel_.workgroup().x);
  const std::uint32_t gx = std::min(groups, 4096u);
  s.dispatch(kernel_, {in, out.write()}, params_, {gx, div_up(groups, gx), 1});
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
