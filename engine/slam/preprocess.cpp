#include "slam/preprocess.hpp"

#include <stdexcept>

namespace semap::shader {
#include "common/camera.glsl"
}

namespace semap::slam {

Preprocess::Preprocess(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, PreprocessConfig config)
    : config_(config),
      metric_(ctx, config.reads),
      bilateral_(ctx, config.bilateral_config, config.reads),
      pyramid_(ctx, config.pyramid_max_diff_m, config.reads),
      vertex_map_(ctx, config.reads),
      normal_map_(ctx, config.reads),
      intensity_(ctx, config.reads),
      depth_in_(ctx, size.pixels(), "depth in"),
      depth_metric_(ctx, size.pixels(), "depth metric"),
      depth_(ctx, size.pixels(), "depth filtered"),
      color_(ctx, size.pixels(), "colour in") {
  if (config.levels == 0 || (size.width >> (config.levels - 1)) < 4 || (size.height >> (config.levels - 1)) < 4)
    throw std::invalid_argument("slam::Preprocess: image too small for the pyramid");
  ImageSize s = size;
  glm::vec4 k = intrinsics;
  for (std::uint32_t l = 0; l < config.levels; ++l) {
    const std::string n = "level " + std::to_string(l);
    levels_.push_back(FrameLevel{s, k, gpu::TypedBuffer<glm::vec4>(ctx, s.pixels(), n + " vertices"),
                                 gpu::TypedBuffer<glm::vec4>(ctx, s.pixels(), n + " normals"),
                                 gpu::TypedBuffer<float>(ctx, s.pixels(), n + " intensity")});
    s = s.half();
    k = shader::half_intrinsics(k);
  }
}

void Preprocess::upload(std::span<const float> depth_m, std::span<const std::uint32_t> rgba) {
  if (depth_m.size() != size().pixels() || rgba.size() != size().pixels())
    throw std::invalid_argument("slam::Preprocess: frame size differs from the configured size");
  depth_in_.upload(depth_m);
  color_.upload(rgba);
}

void Preprocess::record(gpu::CommandStream& s) {
  const ImageSize size0 = size();
  // Level 0: range check, then the bilateral filter; its vertex map is the pyramid's base.
  if (config_.bilateral) {
    metric_.record_float(s, depth_in_, depth_metric_, size0, config_.range);
    bilateral_.record(s, depth_metric_, depth_, size0);
  } else {
    metric_.record_float(s, depth_in_, depth_, size0, config_.range);
  }
  vertex_map_.record(s, depth_, levels_[0].vertices, size0, levels_[0].intrinsics);
  for (std::size_t l = 1; l < levels_.size(); ++l)
    pyramid_.record(s, levels_[l - 1].vertices, levels_[l].vertices, levels_[l - 1].size);
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    auto& level = levels_[l];
    normal_map_.record(s, level.vertices, level.normals, level.size);
    intensity_.record(s, color_, level.intensity, size0, 1u << l);
  }
}

std::vector<std::uint32_t> pack_rgba(std::span<const std::uint8_t> rgb) {
  std::vector<std::uint32_t> out(rgb.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = std::uint32_t(rgb[3 * i]) | std::uint32_t(rgb[3 * i + 1]) << 8 | std::uint32_t(rgb[3 * i + 2]) << 16 |
             0xFF000000u;
  return out;
}

}  // namespace semap::slam
