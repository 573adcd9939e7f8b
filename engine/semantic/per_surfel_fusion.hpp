// The per-surfel baseline as a fusion mode (SemanticFusion's recursive Bayesian update; kernels
// in semantic/surfel_fusion): every surfel keeps N probabilities, multiplied by the CNN output at
// its projection each frame. The probabilities follow the map's compactions.
#pragma once

#include "semantic/fusion.hpp"
#include "semantic/surfel_fusion.hpp"

namespace semap::semantic {

class PerSurfelFusion final : public MapFusion {
public:
  PerSurfelFusion(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t classes,
                  std::uint32_t surfel_capacity, const FusionConfig& config);

  FusionMode mode() const override { return FusionMode::surfel; }
  void record(gpu::CommandStream& s, const FusionFrame& f) override;

  void record_class_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) override;
  std::vector<std::uint8_t> read_class_map() override;
  void record_label_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) override;
  std::vector<std::uint32_t> read_label_map() override;
  SurfelSemantics surfel_semantics(slam::SurfelMap& map) override;

private:
  void follow_compaction(gpu::CommandStream& s, slam::SurfelMap& map);

  FusionConfig config_;
  ImageSize size_;
  glm::vec4 intrinsics_;
  SurfelFusion fusion_;
  slam::RenderTarget view_;
  gpu::TypedBuffer<std::uint32_t> classes_;
  gpu::TypedBuffer<float> class_prob_;
  std::uint64_t compactions_seen_ = 0;
};

}  // namespace semap::semantic
