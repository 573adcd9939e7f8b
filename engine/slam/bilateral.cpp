#include "slam/bilateral.hpp"

namespace semap::shader {
#include "common/filter.glsl"
}

namespace semap::slam {

shader::BilateralParams bilateral_params(const BilateralConfig& c, ImageSize size) {
  return {.width = size.width,
          .height = size.height,
          .radius = c.radius,
          .inv_2ss = 1.0f / (2.0f * c.sigma_space_px * c.sigma_space_px),
          .inv_2sd = 1.0f / (2.0f * c.sigma_depth_m * c.sigma_depth_m),
          .max_diff = 3.0f * c.sigma_depth_m,
          .pad0 = 0u,
          .pad1 = 0u};
}

Bilateral::Bilateral(gpu::Context& ctx, BilateralConfig config, gpu::MapReads reads)
    : kernels_(ctx, kernels::slam_bilateral_texels, kernels::slam_bilateral, gpu::image_workgroup(ctx), reads), config_(config) {}

void Bilateral::record(gpu::CommandStream& s, const gpu::Buffer& depth_in, gpu::Buffer& depth_out,
                       ImageSize size) const {
  depth_in.check_range(0, size.pixels() * 4, "slam/bilateral input");
  depth_out.check_range(0, size.pixels() * 4, "slam/bilateral output");
  // Per pixel: its depth read and written once; per tap ~12 flops (weight, exp, sums).
  const double px = double(size.pixels()), taps = double(2 * config_.radius + 1) * (2 * config_.radius + 1);
  s.annotate({.read_bytes = px * 4, .written_bytes = px * 4, .flops = px * taps * 12, .flops_known = true});
  constexpr std::uint32_t kPixelsPerInvocation = 4;  // PX of slam/bilateral
  kernels_.dispatch_map(s, depth_in, gpu::MapElement::f32, size.pixels(), gpu::writes(depth_out),
                        bilateral_params(config_, size),
                        (size.width + kPixelsPerInvocation - 1) / kPixelsPerInvocation, size.height);
}

std::vector<float> bilateral_cpu(std::span<const float> depth, ImageSize size, BilateralConfig config) {
  const auto p = bilateral_params(config, size);
  const int w = static_cast<int>(size.width), h = static_cast<int>(size.height);
  std::vector<float> out(depth.size(), 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float dc = depth[std::size_t(y) * w + x];
      if (dc <= 0.0f) continue;
      float sum = 0.0f, wsum = 0.0f;
      for (int dy = -p.radius; dy <= p.radius; ++dy)
        for (int dx = -p.radius; dx <= p.radius; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          const float dn = depth[std::size_t(yy) * w + xx];
          const float wt = shader::bilateral_weight(dx, dy, dc, dn, p.inv_2ss, p.inv_2sd, p.max_diff);
          sum += wt * dn;
          wsum += wt;
        }
      out[std::size_t(y) * w + x] = sum / wsum;
    }
  return out;
}

}  // namespace semap::slam
