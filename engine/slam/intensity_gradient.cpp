#include "slam/intensity_gradient.hpp"

namespace semap::shader {
#include "common/filter.glsl"
}

namespace semap::slam {

IntensityGradient::IntensityGradient(gpu::Context& ctx, gpu::MapReads reads)
    : kernels_(ctx, kernels::slam_intensity_gradient_texels, kernels::slam_intensity_gradient, gpu::image_workgroup(ctx), reads) {}

void IntensityGradient::record(gpu::CommandStream& s, const gpu::Buffer& intensity, gpu::Buffer& gradient,
                               ImageSize size) const {
  intensity.check_range(0, size.pixels() * 4, "slam/intensity_gradient input");
  gradient.check_range(0, size.pixels() * 16, "slam/intensity_gradient output");
  const shader::IntensityParams p{.in_width = size.width,
                                  .in_height = size.height,
                                  .out_width = size.width,
                                  .out_height = size.height,
                                  .stride = 1u,
                                  .pad0 = 0u,
                                  .pad1 = 0u,
                                  .pad2 = 0u};
  kernels_.dispatch_map(s, intensity, gpu::MapElement::f32, size.pixels(), gpu::writes(gradient), p, size.width,
                        size.height);
}

std::vector<glm::vec4> intensity_gradient_cpu(std::span<const float> in, ImageSize size) {
  const std::size_t w = size.width;
  std::vector<glm::vec4> out(size.pixels());
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x) {
      const std::size_t i = y * w + x;
      if (x == 0 || y == 0 || x + 1 >= size.width || y + 1 >= size.height) {
        out[i] = glm::vec4(in[i], 0.0f, 0.0f, 0.0f);
        continue;
      }
      out[i] = shader::sobel_gradient(in[i - w - 1], in[i - w], in[i - w + 1], in[i - 1], in[i], in[i + 1],
                                      in[i + w - 1], in[i + w], in[i + w + 1]);
    }
  return out;
}

}  // namespace semap::slam
