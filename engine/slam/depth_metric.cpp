#include "slam/depth_metric.hpp"

#include "gpu/kernel.hpp"

namespace semap::shader {
#include "common/depth.glsl"
}

namespace semap::slam {

DepthMetric::DepthMetric(gpu::Context& ctx, gpu::MapReads reads)
    : kernels_(ctx, kernels::slam_depth_metric_texels, kernels::slam_depth_metric, gpu::image_workgroup(ctx), reads) {}

void DepthMetric::record_raw(gpu::CommandStream& s, const gpu::Buffer& depth_raw, gpu::Buffer& depth_m,
                             ImageSize size, RawDepthFormat format, DepthRange range) const {
  const shader::DepthMetricParams p{.width = size.width,
                                    .height = size.height,
                                    .raw_u16 = 1u,
                                    .invalid_raw = format.invalid_raw,
                                    .scale = format.scale,
                                    .min_m = range.min_m,
                                    .max_m = range.max_m,
                                    .pad0 = 0u};
  depth_raw.check_range(0, (size.pixels() + 1) / 2 * 4, "slam/depth_metric raw input");
  depth_m.check_range(0, size.pixels() * 4, "slam/depth_metric output");
  kernels_.dispatch_map(s, depth_raw, gpu::MapElement::u32, (size.pixels() + 1) / 2, gpu::writes(depth_m), p, size.width,
                        size.height);
}

void DepthMetric::record_float(gpu::CommandStream& s, const gpu::Buffer& depth_in, gpu::Buffer& depth_m,
                               ImageSize size, DepthRange range) const {
  const shader::DepthMetricParams p{.width = size.width,
                                    .height = size.height,
                                    .raw_u16 = 0u,
                                    .invalid_raw = 0u,
                                    .scale = 1.0f,
                                    .min_m = range.min_m,
                                    .max_m = range.max_m,
                                    .pad0 = 0u};
  depth_in.check_range(0, size.pixels() * 4, "slam/depth_metric input");
  depth_m.check_range(0, size.pixels() * 4, "slam/depth_metric output");
  kernels_.dispatch_map(s, depth_in, gpu::MapElement::u32, size.pixels(), gpu::writes(depth_m), p, size.width,
                        size.height);
}

std::vector<float> depth_metric_cpu(std::span<const std::uint16_t> raw, RawDepthFormat format, DepthRange range) {
  std::vector<float> out(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    out[i] = shader::depth_from_raw(raw[i], format.invalid_raw, format.scale, range.min_m, range.max_m);
  return out;
}

std::vector<float> depth_metric_cpu(std::span<const float> depth, DepthRange range) {
  std::vector<float> out(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i) out[i] = shader::metric_depth(depth[i], range.min_m, range.max_m);
  return out;
}

std::size_t pixels_in_range(std::span<const float> depth_m, DepthRange range) {
  std::size_t n = 0;
  for (const float d : depth_m) n += d >= range.min_m && d <= range.max_m;
  return n;
}

}  // namespace semap::slam
