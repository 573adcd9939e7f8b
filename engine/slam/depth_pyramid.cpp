#include "slam/depth_pyramid.hpp"

namespace semap::shader {
#include "common/depth.glsl"
}

namespace semap::slam {

DepthPyramid::DepthPyramid(gpu::Context& ctx, float max_diff_m)
    : kernel_(ctx, "slam/depth_pyramid", gpu::image_workgroup(ctx)), max_diff_(max_diff_m) {}

void DepthPyramid::record(gpu::CommandStream& s, const gpu::Buffer& depth_in, gpu::Buffer& depth_out,
                          ImageSize in) const {
  const ImageSize out = in.half();
  if (out.pixels() == 0) throw std::invalid_argument("slam/depth_pyramid: input smaller than 2×2");
  depth_in.check_range(0, in.pixels() * 4, "slam/depth_pyramid input");
  depth_out.check_range(0, out.pixels() * 4, "slam/depth_pyramid output");
  const shader::PyramidParams p{in.width, in.height, out.width, out.height, max_diff_, 0u, 0u, 0u};
  s.dispatch(kernel_, {gpu::reads(depth_in), gpu::writes(depth_out)}, p, kernel_.groups_for(out.width, out.height));
}

std::vector<float> depth_pyramid_cpu(std::span<const float> d, ImageSize in, float max_diff_m) {
  const ImageSize out = in.half();
  std::vector<float> result(out.pixels());
  for (std::uint32_t y = 0; y < out.height; ++y)
    for (std::uint32_t x = 0; x < out.width; ++x) {
      const std::size_t i = std::size_t{2 * y} * in.width + 2 * x;
      result[std::size_t{y} * out.width + x] =
          shader::pyramid_depth(d[i], d[i + 1], d[i + in.width], d[i + in.width + 1], max_diff_m);
    }
  return result;
}

}  // namespace semap::slam
