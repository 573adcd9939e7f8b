// The CNN alone, no map (the paper's frame-wise baseline): the class map is the last frame's
// CNN argmax, upsampled ×cell by nearest neighbour; nothing is fused or stored.
#pragma once

#include "semantic/fusion.hpp"

namespace semap::semantic {

class FrameOnlyFusion final : public MapFusion {
public:
  FrameOnlyFusion(gpu::Context& ctx, ImageSize size, const FusionConfig& config);

  FusionMode mode() const override { return FusionMode::frame; }
  void record(gpu::CommandStream& s, const FusionFrame& f) override;

  void record_class_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) override;
  std::vector<std::uint8_t> read_class_map() override;
  void record_label_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) override;
  std::vector<std::uint32_t> read_label_map() override;
  SurfelSemantics surfel_semantics(slam::SurfelMap& map) override;

private:
  ImageSize size_, cells_;
  gpu::TypedBuffer<std::uint32_t> last_classes_;  // the last frame's CNN argmax per cell
};

// Nearest-neighbour upsampling of a per-cell class map to `size` (cells: size / cell).
std::vector<std::uint8_t> upsample_classes(std::span<const std::uint32_t> cells, ImageSize cell_size, ImageSize size);

}  // namespace semap::semantic
