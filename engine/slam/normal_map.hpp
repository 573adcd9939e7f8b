// Kernel slam/normal_map: vertex map -> unit normals facing the camera (w = 1 valid).
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/preprocess_params.hpp"

#include <span>
#include <vector>

namespace semap::slam {

class NormalMap {
public:
  explicit NormalMap(gpu::Context& ctx);
  void record(gpu::CommandStream& s, const gpu::Buffer& vertices, gpu::Buffer& normals, ImageSize size) const;

private:
  gpu::TypedKernel<shader::ImageParams> kernel_;
};

std::vector<glm::vec4> normal_map_cpu(std::span<const glm::vec4> vertices, ImageSize size);

}  // namespace semap::slam
