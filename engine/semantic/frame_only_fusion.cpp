#include "semantic/frame_only_fusion.hpp"

#include <algorithm>

namespace semap::semantic {

std::vector<std::uint8_t> upsample_classes(std::span<const std::uint32_t> cells, ImageSize cell_size, ImageSize size) {
  std::vector<std::uint8_t> out(size.pixels());
  const std::uint32_t f = size.width / cell_size.width;
  for (std::uint32_t y = 0; y < size.height; ++y)
    for (std::uint32_t x = 0; x < size.width; ++x)
      out[std::size_t{y} * size.width + x] = static_cast<std::uint8_t>(
          cells[std::min(y / f, cell_size.height - 1) * cell_size.width + std::min(x / f, cell_size.width - 1)]);
  return out;
}

FrameOnlyFusion::FrameOnlyFusion(gpu::Context& ctx, ImageSize size, const FusionConfig& config)
    : size_(size),
      cells_{size.width / config.cell, size.height / config.cell},
      last_classes_(ctx, cells_.pixels(), "CNN classes (last frame)", gpu::MemoryUse::readback) {}

void FrameOnlyFusion::record(gpu::CommandStream& s, const FusionFrame& f) {
  s.copy(f.cnn_classes, last_classes_, cells_.pixels() * 4);
}

void FrameOnlyFusion::record_class_map(gpu::CommandStream&, slam::SurfelMap&, const glm::mat4&) {}

std::vector<std::uint8_t> FrameOnlyFusion::read_class_map() {
  return upsample_classes(last_classes_.download(), cells_, size_);
}

void FrameOnlyFusion::record_label_map(gpu::CommandStream&, slam::SurfelMap&, const glm::mat4&) {}

std::vector<std::uint32_t> FrameOnlyFusion::read_label_map() { return no_labels(size_); }

SurfelSemantics FrameOnlyFusion::surfel_semantics(slam::SurfelMap& map) { return unlabelled_surfels(map); }

}  // namespace semap::semantic
