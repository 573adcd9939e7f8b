// Kernels semantic/label_map and semantic/class_map: from a map rendering's index image (the
// winning surfel per pixel) to the segmentation map L and to the class map with its
// probability — what the fusion reads every frame and what the evaluation and pictures show.
#pragma once

#include "gpu/command_stream.hpp"
#include "gpu/texel_variants.hpp"
#include "semantic/fusion_params.hpp"
#include "semantic/block_fusion.hpp"
#include "base/image_size.hpp"
#include "slam/slam_params.hpp"

#include <string>
#include <span>
#include <vector>

namespace semap::semantic {

class SemanticRender {
public:
  // texel_reads: semantic/label_map reads through texel views (its _texels variant) wherever the
  // inputs fit one on this device; false: storage buffers always (the same map).
  explicit SemanticRender(gpu::Context& ctx, bool texel_reads = true);
  // index: surfel id per pixel (0xFFFFFFFF empty); resolve: label_capacity entries mapping
  // each label to the label it now stands for (merges); out: L per pixel.
  void record_label_map(gpu::CommandStream& s, const gpu::Buffer& index, const gpu::Buffer& surfels,
                        const gpu::Buffer& resolve, gpu::Buffer& label_map, ImageSize size,
                        std::uint32_t label_capacity) const;
  // The variant of the last record_label_map ("semantic/label_map_texels" or "semantic/label_map").
  std::string last_label_map_kernel() const { return label_map_.last_kernel(); }
  void record_class_map(gpu::CommandStream& s, const gpu::Buffer& label_map, LabelProbabilities& table,
                        gpu::Buffer& classes, gpu::Buffer& class_prob, ImageSize size) const;

private:
  gpu::TexelVariants<shader::LabelRenderParams> label_map_;
  gpu::TypedKernel<shader::LabelRenderParams> class_map_;
};

std::vector<std::uint32_t> label_map_cpu(std::span<const std::uint32_t> index, std::span<const shader::Surfel> surfels,
                                         std::span<const std::uint32_t> resolve);
// Returns (class, probability) per pixel.
std::pair<std::vector<std::uint32_t>, std::vector<float>> class_map_cpu(std::span<const std::uint32_t> label_map,
                                                                       std::span<const float> P,
                                                                       std::span<const float> gamma,
                                                                       std::uint32_t classes);

}  // namespace semap::semantic
