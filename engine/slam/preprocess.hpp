// The preprocessing chain of one RGB-D frame (DESIGN.md "Preprocessing"): metric depth ->
// bilateral filter -> vertex map -> 3-level vertex pyramid, normal maps per level, and the intensity
// image per level for the photometric term. Owns its per-frame buffers; records, never submits.
#pragma once

#include "gpu/buffer.hpp"
#include "gpu/command_stream.hpp"
#include "slam/bilateral.hpp"
#include "slam/depth_metric.hpp"
#include "slam/intensity.hpp"
#include "slam/normal_map.hpp"
#include "slam/vertex_map.hpp"
#include "slam/vertex_pyramid.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace semap::slam {

struct PreprocessConfig {
  DepthRange range{};  // valid depth (slam/depth_metric); the map renders out to SurfelMapConfig::far_m
  bool bilateral = true;
  BilateralConfig bilateral_config{};
  float pyramid_max_diff_m = 0.03f;  // vertex pyramid: depth-edge test (slam/vertex_pyramid)
  std::uint32_t levels = 3;
  // The kernels read their input maps through texel buffers where they fit the device's texel
  // limit, else through storage buffers; or always through storage (gpu/texel_variants.hpp).
  gpu::MapReads reads = gpu::MapReads::automatic;
};

struct FrameLevel {
  ImageSize size;
  glm::vec4 intrinsics;  // fx, fy, cx, cy of this level's pixel grid (coarse vertices are block means, near these rays)
  gpu::TypedBuffer<glm::vec4> vertices;  // camera space, w = 1 valid
  gpu::TypedBuffer<glm::vec4> normals;
  gpu::TypedBuffer<float> intensity;
};

class Preprocess {
public:
  Preprocess(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, PreprocessConfig config = {});

  // Host writes of the next frame (call while the device is idle on these buffers):
  // depth in metres (0 invalid), colour as RGBA8 words (r in the low byte).
  void upload(std::span<const float> depth_m, std::span<const std::uint32_t> rgba);
  void record(gpu::CommandStream& s);

  std::size_t levels() const { return levels_.size(); }
  const FrameLevel& level(std::size_t i) const { return levels_.at(i); }
  const gpu::Buffer& color() const { return color_; }
  const gpu::Buffer& depth() const { return depth_; }  // level 0, filtered, metres (0 invalid)
  ImageSize size() const { return levels_.front().size; }
  const PreprocessConfig& config() const { return config_; }

private:
  PreprocessConfig config_;
  DepthMetric metric_;
  Bilateral bilateral_;
  VertexPyramid pyramid_;
  VertexMap vertex_map_;
  NormalMap normal_map_;
  Intensity intensity_;
  gpu::TypedBuffer<float> depth_in_;
  gpu::TypedBuffer<float> depth_metric_;
  gpu::TypedBuffer<float> depth_;
  gpu::TypedBuffer<std::uint32_t> color_;
  std::vector<FrameLevel> levels_;
};

// RGB bytes (3 per pixel) -> RGBA8 words as the kernels read them.
std::vector<std::uint32_t> pack_rgba(std::span<const std::uint8_t> rgb);

}  // namespace semap::slam
