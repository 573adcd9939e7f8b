// Kernel slam/normal_map: vertex map -> unit normals facing the camera (w = 1 valid).
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/preprocess_params.hpp"
#include "gpu/texel_variants.hpp"

#include <span>
#include <vector>

namespace semap::slam {

class NormalMap {
public:
  explicit NormalMap(gpu::Context& ctx, gpu::MapReads reads = gpu::MapReads::automatic);
  void record(gpu::CommandStream& s, const gpu::Buffer& vertices, gpu::Buffer& normals, ImageSize size) const;

  // The variant of the last dispatch: "slam/normal_map_texels" (its input through a texel buffer, where
  // it fits the device's texel limit) or "slam/normal_map" (storage buffers; gpu/texel_variants.hpp).
  std::string last_kernel() const { return kernels_.last_kernel(); }

private:
  gpu::TexelVariants<shader::ImageParams> kernels_;
};

std::vector<glm::vec4> normal_map_cpu(std::span<const glm::vec4> vertices, ImageSize size);

}  // namespace semap::slam
