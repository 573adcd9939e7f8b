// Kernel slam/vertex_map: metric depth -> camera-space vertices (w = 1 valid, 0 invalid).
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/preprocess_params.hpp"
#include "gpu/texel_variants.hpp"

#include <span>
#include <vector>

namespace semap::slam {

class VertexMap {
public:
  explicit VertexMap(gpu::Context& ctx, gpu::MapReads reads = gpu::MapReads::automatic);
  void record(gpu::CommandStream& s, const gpu::Buffer& depth_m, gpu::Buffer& vertices, ImageSize size,
              glm::vec4 intrinsics) const;

  // The variant of the last dispatch: "slam/vertex_map_texels" (its input through a texel buffer, where
  // it fits the device's texel limit) or "slam/vertex_map" (storage buffers; gpu/texel_variants.hpp).
  std::string last_kernel() const { return kernels_.last_kernel(); }

private:
  gpu::TexelVariants<shader::ImageParams> kernels_;
};

std::vector<glm::vec4> vertex_map_cpu(std::span<const float> depth_m, ImageSize size, glm::vec4 intrinsics);

}  // namespace semap::slam
