// Kernel slam/vertex_map: metric depth -> camera-space vertices (w = 1 valid, 0 invalid).
#pragma once

#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/preprocess_params.hpp"

#include <span>
#include <vector>

namespace semap::slam {

class VertexMap {
public:
  explicit VertexMap(gpu::Context& ctx);
  void record(gpu::CommandStream& s, const gpu::Buffer& depth_m, gpu::Buffer& vertices, ImageSize size,
              glm::vec4 intrinsics) const;

private:
  gpu::TypedKernel<shader::ImageParams> kernel_;
};

std::vector<glm::vec4> vertex_map_cpu(std::span<const float> depth_m, ImageSize size, glm::vec4 intrinsics);

}  // namespace semap::slam
