// The per-surfel baseline (SemanticFusion's recursive Bayesian update, DESIGN.md "Per-surfel
// baseline"), on the same map and CNN output: kernels semantic/surfel_fusion,
// semantic/surfel_compact and semantic/surfel_class_map. It exists to be measured against the
// segment-wise fusion in time and memory (surfels × N floats). The probabilities follow the
// map's compactions through its remap; each slot carries a stamp (the creation frame + 1 of the
// surfel it belongs to), so a new surfel in a reused slot starts from the uniform prior.
#pragma once

#include "gpu/command_stream.hpp"
#include "semantic/fusion_params.hpp"
#include "base/image_size.hpp"
#include "slam/depth_tolerance.hpp"
#include "slam/slam_params.hpp"

#include <span>
#include <vector>

namespace semap::semantic {

class SurfelFusion {
public:
  SurfelFusion(gpu::Context& ctx, std::uint32_t surfel_capacity, std::uint32_t classes, std::uint32_t cell = 8,
               slam::DepthTolerance visibility = {});

  // surfels: the map's live surfels (surfel_count of them); depth: the closest depth per pixel
  // (float bits, 0xFFFFFFFF empty) rendered at world_to_camera with `intrinsics` (W × H);
  // prob: S̃ as N × cells.
  void record_update(gpu::CommandStream& s, const gpu::Buffer& surfels, std::uint32_t surfel_count,
                     const gpu::Buffer& depth, const gpu::Buffer& prob, const glm::mat4& world_to_camera,
                     glm::vec4 intrinsics, ImageSize size);
  // After the map compacted: entries follow remap (slam::SurfelMap::remap(), remap_count()).
  void record_compact(gpu::CommandStream& s, const gpu::Buffer& remap, std::uint32_t remap_count);
  void record_class_map(gpu::CommandStream& s, const gpu::Buffer& index, const gpu::Buffer& surfels,
                        gpu::Buffer& classes, gpu::Buffer& class_prob, ImageSize size);

  gpu::TypedBuffer<float>& probabilities() { return probabilities_[current_]; }
  gpu::TypedBuffer<std::uint32_t>& stamps() { return stamps_[current_]; }
  std::uint32_t classes() const { return classes_; }
  // Bytes of class probabilities the baseline holds for `surfels` surfels (N floats each).
  std::size_t bytes_for(std::uint32_t surfels) const { return std::size_t{surfels} * classes_ * sizeof(float); }

private:
  std::uint32_t capacity_, classes_, cell_;
  slam::DepthTolerance visibility_;
  gpu::TypedKernel<shader::SurfelFusionParams> update_;
  gpu::TypedKernel<shader::SurfelCompactParams> compact_;
  gpu::TypedKernel<shader::SurfelClassMapParams> class_map_;
  gpu::TypedBuffer<float> probabilities_[2];
  gpu::TypedBuffer<std::uint32_t> stamps_[2];
  int current_ = 0;
};

// CPU reference (same visibility and stamp rules). surfel_prob: surfels × N, stamps: surfels.
void surfel_fusion_cpu(std::span<const shader::Surfel> surfels, std::span<const std::uint32_t> depth,
                       std::span<const float> prob, const glm::mat4& world_to_camera, glm::vec4 intrinsics,
                       ImageSize size, std::uint32_t cell, std::uint32_t classes, std::span<float> surfel_prob,
                       std::span<std::uint32_t> stamps, slam::DepthTolerance visibility = {});

}  // namespace semap::semantic
