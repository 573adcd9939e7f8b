// Kernel slam/bilateral: edge-preserving smoothing of metric depth ahead of the pyramid.
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/slam_params.hpp"
#include "gpu/texel_variants.hpp"

#include <span>
#include <vector>

namespace semap::slam {

struct BilateralConfig {
  int radius = 2;             // 5×5 window
  float sigma_space_px = 2.0f;
  float sigma_depth_m = 0.02f;
};

class Bilateral {
public:
  explicit Bilateral(gpu::Context& ctx, BilateralConfig config = {}, gpu::MapReads reads = gpu::MapReads::automatic);
  void record(gpu::CommandStream& s, const gpu::Buffer& depth_in, gpu::Buffer& depth_out, ImageSize size) const;
  const BilateralConfig& config() const { return config_; }

  // The variant of the last dispatch: "slam/bilateral_texels" (its input through a texel buffer, where
  // it fits the device's texel limit) or "slam/bilateral" (storage buffers; gpu/texel_variants.hpp).
  std::string last_kernel() const { return kernels_.last_kernel(); }

private:
  gpu::TexelVariants<shader::BilateralParams> kernels_;
  BilateralConfig config_;
};

shader::BilateralParams bilateral_params(const BilateralConfig& c, ImageSize size);
std::vector<float> bilateral_cpu(std::span<const float> depth, ImageSize size, BilateralConfig config = {});

}  // namespace semap::slam
