// The per-surfel baseline (SemanticFusion's recursive Bayesian update, DESIGN.md "Per-surfel
// baseline"), on the same map and CNN output: kernels semantic/surfel_fusion and
// semantic/surfel_class_map. It exists to be measured against the segment-wise fusion in time
// and memory (surfel capacity × N floats).
#pragma once

#include "gpu/command_stream.hpp"
#include "semantic/fusion_params.hpp"
#include "slam/image_size.hpp"
#include "slam/slam_params.hpp"

#include <span>
#include <vector>

namespace semap::semantic {

class SurfelFusion {
public:
  SurfelFusion(gpu::Context& ctx, std::uint32_t surfel_capacity, std::uint32_t classes, std::uint32_t cell = 8);

  // surfels: the map's live surfels (surfel_count of them); index: the index image rendered at
  // world_to_camera with `intrinsics` (size = W × H); prob: S̃ as N × cells.
  void record_update(gpu::CommandStream& s, const gpu::Buffer& surfels, std::uint32_t surfel_count,
                     const gpu::Buffer& index, const gpu::Buffer& prob, const glm::mat4& world_to_camera,
                     glm::vec4 intrinsics, ImageSize size);
  void record_class_map(gpu::CommandStream& s, const gpu::Buffer& index, gpu::Buffer& classes, gpu::Buffer& class_prob,
                        ImageSize size) const;

  gpu::TypedBuffer<float>& probabilities() { return probabilities_; }
  std::size_t bytes_for(std::uint32_t surfels) const { return std::size_t{surfels} * classes_ * sizeof(float); }

private:
  std::uint32_t capacity_, classes_, cell_;
  gpu::TypedKernel<shader::SurfelFusionParams> update_;
  gpu::TypedKernel<shader::LabelRenderParams> class_map_;
  gpu::TypedBuffer<float> probabilities_;
};

// CPU reference (same visibility rule: the surfel wins the index image at its projection).
void surfel_fusion_cpu(std::span<const shader::Surfel> surfels, std::span<const std::uint32_t> index,
                       std::span<const float> prob, const glm::mat4& world_to_camera, glm::vec4 intrinsics,
                       ImageSize size, std::uint32_t cell, std::uint32_t classes, std::span<float> surfel_prob);

}  // namespace semap::semantic
