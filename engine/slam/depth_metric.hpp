// Kernel slam/depth_metric: sensor depth (uint16 raw + scale, or float metres) to metric depth
// with every unusable value (0, out of range, NaN, infinite) set to 0 = invalid.
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/preprocess_params.hpp"
#include "gpu/texel_variants.hpp"

#include <span>
#include <vector>

namespace semap::slam {

struct DepthRange {
  float min_m = 0.1f;
  float max_m = 8.0f;
};

struct RawDepthFormat {
  float scale = 5000.0f;           // raw units per metre (TUM 5000, 7-Scenes 1000)
  std::uint32_t invalid_raw = 0;   // a second no-measurement code (65535), 0 if none
};

class DepthMetric {
public:
  explicit DepthMetric(gpu::Context& ctx, gpu::MapReads reads = gpu::MapReads::automatic);
  // depth_raw: packed uint16 (2 per 32-bit word, little-endian), size.pixels() values.
  void record_raw(gpu::CommandStream& s, const gpu::Buffer& depth_raw, gpu::Buffer& depth_m, ImageSize size,
                  RawDepthFormat format, DepthRange range) const;
  // depth_in: float metres.
  void record_float(gpu::CommandStream& s, const gpu::Buffer& depth_in, gpu::Buffer& depth_m, ImageSize size,
                    DepthRange range) const;

  // The variant of the last dispatch: "slam/depth_metric_texels" (its input through a texel buffer, where
  // it fits the device's texel limit) or "slam/depth_metric" (storage buffers; gpu/texel_variants.hpp).
  std::string last_kernel() const { return kernels_.last_kernel(); }

private:
  gpu::TexelVariants<shader::DepthMetricParams> kernels_;
};

std::vector<float> depth_metric_cpu(std::span<const std::uint16_t> raw, RawDepthFormat format, DepthRange range);
std::vector<float> depth_metric_cpu(std::span<const float> depth, DepthRange range);

// Depths in metres inside the range (the base of the tracker's inlier ratio).
std::size_t pixels_in_range(std::span<const float> depth_m, DepthRange range);

}  // namespace semap::slam
