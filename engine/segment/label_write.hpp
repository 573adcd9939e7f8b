// Kernels segment/label_write and segment/label_histogram: the surfels visible at the current
// pose take their frame segment's label (with the label-confidence rule of common/label.glsl),
// and the count of surfels per label that label recycling needs (surfels of merged-away labels
// moved to the labels they merged into).
#pragma once

#include "gpu/command_stream.hpp"
#include "gpu/texel_variants.hpp"
#include "segment/segment_params.hpp"
#include "base/image_size.hpp"
#include "slam/depth_tolerance.hpp"
#include "slam/slam_params.hpp"

#include <span>
#include <string>
#include <vector>

namespace semap::segment {

class LabelWrite {
public:
  // texel_reads: read the surfels, depth and labels through texel views (segment/label_write_texels)
  // wherever they fit one on this device; false: storage buffers always (the same labels).
  explicit LabelWrite(gpu::Context& ctx, std::uint32_t max_confidence = 10, slam::DepthTolerance visibility = {},
                      bool texel_reads = true);
  // surfels: the map's live surfels; depth: the closest depth per pixel (float bits, 0xFFFFFFFF
  // empty) of a rendering at world_to_camera with `intrinsics`; frame_labels: per-pixel labels
  // from propagate_labels.
  void record_write(gpu::CommandStream& s, gpu::Buffer& surfels, std::uint32_t surfel_count, const gpu::Buffer& depth,
                    const gpu::Buffer& frame_labels, const glm::mat4& world_to_camera, glm::vec4 intrinsics,
                    ImageSize size, std::uint32_t label_capacity) const;
  // The variant of the last record_write ("segment/label_write_texels" or "segment/label_write").
  std::string last_write_kernel() const { return write_.last_kernel(); }
  // holders: label_capacity uints, overwritten; resolve: label_capacity uints, each label's root
  // (>= label_capacity: none). Surfels holding a merged-away label move to its root.
  void record_histogram(gpu::CommandStream& s, gpu::Buffer& surfels, std::uint32_t surfel_count,
                        const gpu::Buffer& resolve, gpu::Buffer& holders, std::uint32_t label_capacity) const;

private:
  std::uint32_t max_confidence_;
  slam::DepthTolerance visibility_;
  gpu::TexelVariants<shader::LabelWriteParams> write_;
  gpu::TypedKernel<shader::LabelHistogramParams> histogram_;
};

// CPU references (the same visibility rule).
void label_write_cpu(std::span<shader::Surfel> surfels, std::span<const std::uint32_t> depth,
                     std::span<const std::uint32_t> frame_labels, const glm::mat4& world_to_camera,
                     glm::vec4 intrinsics, ImageSize size, std::uint32_t label_capacity, std::uint32_t max_confidence,
                     slam::DepthTolerance visibility = {});
std::vector<std::uint32_t> label_histogram_cpu(std::span<shader::Surfel> surfels, std::span<const std::uint32_t> resolve,
                                               std::uint32_t label_capacity);

}  // namespace semap::segment
