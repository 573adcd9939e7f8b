#include "slam/intensity.hpp"

#include <stdexcept>

namespace semap::shader {
#include "common/filter.glsl"
}

namespace semap::slam {

Intensity::Intensity(gpu::Context& ctx, gpu::MapReads reads)
    : kernels_(ctx, kernels::slam_intensity_texels, kernels::slam_intensity, gpu::image_workgroup(ctx), reads) {}

void Intensity::record(gpu::CommandStream& s, const gpu::Buffer& color, gpu::Buffer& intensity, ImageSize in,
                       std::uint32_t stride) const {
  if (stride == 0) throw std::invalid_argument("slam/intensity: stride 0");
  const ImageSize out{in.width / stride, in.height / stride};
  color.check_range(0, in.pixels() * 4, "slam/intensity colour");
  intensity.check_range(0, out.pixels() * 4, "slam/intensity output");
  const shader::IntensityParams p{.in_width = in.width,
                                  .in_height = in.height,
                                  .out_width = out.width,
                                  .out_height = out.height,
                                  .stride = stride,
                                  .pad0 = 0u,
                                  .pad1 = 0u,
                                  .pad2 = 0u};
  kernels_.dispatch_map(s, color, gpu::MapElement::u32, in.pixels(), gpu::writes(intensity), p, out.width, out.height);
}

std::vector<float> intensity_cpu(std::span<const std::uint32_t> color, ImageSize in, std::uint32_t stride) {
  const ImageSize out{in.width / stride, in.height / stride};
  std::vector<float> result(out.pixels());
  for (std::uint32_t y = 0; y < out.height; ++y)
    for (std::uint32_t x = 0; x < out.width; ++x) {
      float sum = 0.0f;
      for (std::uint32_t dy = 0; dy < stride; ++dy)
        for (std::uint32_t dx = 0; dx < stride; ++dx)
          sum += shader::intensity_of(color[std::size_t(y * stride + dy) * in.width + x * stride + dx]);
      result[std::size_t(y) * out.width + x] = sum / float(stride * stride);
    }
  return result;
}

}  // namespace semap::slam
