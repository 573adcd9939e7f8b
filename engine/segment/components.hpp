// Kernels segment/components_{local,merge,compress}: connected components of the non-edge
// pixels of B (4-connectivity), block-based on the device (after Playne & Hawick 2018): 8×8
// tiles solved as bit masks, then union-find along their borders, then every pixel pointed at
// its root while the areas are counted, in three dispatches with no host round trip. Each pixel
// ends with its component's root, the smallest pixel index in the component (deterministic), or
// kNoLabel on edges; area[root] counts the component's pixels.
#pragma once

#include "gpu/command_stream.hpp"
#include "segment/segment_params.hpp"
#include "base/image_size.hpp"

#include <span>
#include <vector>

namespace semap::segment {

inline constexpr std::uint32_t kNoLabel = 0xFFFFFFFFu;

class Components {
public:
  explicit Components(gpu::Context& ctx);
  // labels and area: size.pixels() uint each.
  void record(gpu::CommandStream& s, const gpu::Buffer& edges, gpu::Buffer& labels, gpu::Buffer& area,
              ImageSize size) const;

private:
  gpu::TypedKernel<shader::ComponentParams> local_, merge_, compress_;
};

// CPU reference: sequential union-find with the same rule (root = smallest index).
std::vector<std::uint32_t> components_cpu(std::span<const std::uint32_t> edges, ImageSize size);

}  // namespace semap::segment
