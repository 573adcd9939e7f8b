// Kernel segment/geometric_edges: the geometric edge map B^g (concavity and distance criteria
// of Tateno et al. 2015 over the 8-neighbourhood; 1 = edge or invalid).
#pragma once

#include "gpu/command_stream.hpp"
#include "gpu/texel_variants.hpp"
#include "segment/segment_params.hpp"
#include "base/image_size.hpp"

#include <span>
#include <vector>

namespace semap::segment {

struct GeometricEdgeConfig {
  float tau_concavity = 0.06f;   // 1 − cos(≈20°)
  float tau_dist_base = 0.005f;  // metres at z = 0
  float tau_dist_quad = 0.006f;  // metres per m² of depth (Kinect axial noise grows with z²)
};

class GeometricEdges {
public:
  // texel_reads: read the maps through texel views (segment/geometric_edges_texels) wherever a
  // frame's maps fit one on this device; false: always through storage buffers (the same map).
  explicit GeometricEdges(gpu::Context& ctx, bool texel_reads = true);
  void record(gpu::CommandStream& s, const gpu::Buffer& vertices, const gpu::Buffer& normals, gpu::Buffer& edges,
              ImageSize size, const GeometricEdgeConfig& config) const;
  // The variant record uses for a frame of this size.
  bool reads_texels(ImageSize size) const;

private:
  gpu::TexelVariants<shader::GeometricEdgeParams> kernels_;
};

std::vector<std::uint32_t> geometric_edges_cpu(std::span<const glm::vec4> vertices, std::span<const glm::vec4> normals,
                                               ImageSize size, const GeometricEdgeConfig& config);

}  // namespace semap::segment
