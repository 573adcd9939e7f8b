// Kernels that read their large inputs through uniform texel buffers where the device allows,
// and through storage buffers where it does not: one shader source built twice (NAME and
// NAME_texels with TEXELS=1, shaders/variants.cmake), chosen per dispatch.
//
// Why: on llvmpipe (lavapipe, Mesa 22.3) a storage-buffer load compiles to a loop over the SIMD
// lanes with a branch per lane, while a texelFetch from a samplerBuffer gathers (7× faster
// gathered vec4 loads, benchmarks/gpu/texel_gather_probe; benchmarks/RESULTS.md, issue 13).
// Why both: Vulkan guarantees only 65,536 texels per view (maxTexelBufferElements; lavapipe and
// desktop GPUs have 2^27 or more), so a map larger than the device's limit, e.g. 320×240 on a
// device with the minimum, is read through the storage variant. Both read the same words and
// compute the same results, bit for bit.
#pragma once

#include "gpu/command_stream.hpp"
#include "gpu/kernel.hpp"

#include <optional>
#include <string>
#include <utility>

namespace semap::gpu {

enum class MapReads {
  automatic,  // texel buffers where every input view fits the device's texel limit, else storage
  storage,    // storage buffers always (tests of that variant; comparisons)
};

// The element type of an input map: its view's format (RGBA32F, R32F, R32UI) and size.
enum class MapElement { vec4, f32, u32 };

// One map bound from its buffer's start: `count` elements as a texel view, or the same bytes as
// a storage binding.
inline BufferUse map_input(const Buffer& b, MapElement e, std::size_t count, bool texels) {
  const std::size_t bytes = count * (e == MapElement::vec4 ? 16 : 4);
  const VkFormat format = e == MapElement::vec4 ? VK_FORMAT_R32G32B32A32_SFLOAT
                          : e == MapElement::f32 ? VK_FORMAT_R32_SFLOAT
                                                 : VK_FORMAT_R32_UINT;
  return texels ? reads_texels(b, format, 0, bytes) : reads(b, 0, bytes);
}

template <typename Push>
class TexelVariants {
public:
  // texels / storage: the two builds of one source; each made on its first dispatch (a pipeline
  // each), with its own specialization constants (a constant names the kernel it belongs to).
  TexelVariants(Context& ctx, KernelId texels, KernelId storage, Workgroup workgroup,
                MapReads reads, SpecConstants texel_constants = {}, SpecConstants storage_constants = {})
      : ctx_(&ctx),
        ids_{storage, texels},
        constants_{std::move(storage_constants), std::move(texel_constants)},
        workgroup_(workgroup),
        reads_(reads) {}

  // Whether a dispatch whose largest input view holds `count` texels reads through texel buffers.
  bool reads_texels(std::size_t count) const {
    return reads_ == MapReads::automatic && count <= ctx_->limits().maxTexelBufferElements;
  }
  // The variant for that choice.
  TypedKernel<Push>& kernel(bool texels) const {
    auto& k = kernels_[texels ? 1 : 0];
    if (!k) k.emplace(*ctx_, ids_[texels ? 1 : 0], workgroup_, constants_[texels ? 1 : 0]);
    last_ = texels ? 1 : 0;
    return *k;
  }
  // A kernel of one input map (binding 0, `count` elements) and one output (binding 1) over an
  // nx × ny grid of invocations: the variant that fits.
  void dispatch_map(CommandStream& s, const Buffer& input, MapElement element, std::size_t count,
                    BufferUse output, const Push& push, std::uint32_t nx, std::uint32_t ny) const {
    const bool texels = reads_texels(count);
    const TypedKernel<Push>& k = kernel(texels);
    s.dispatch(k, {map_input(input, element, count, texels), output}, push, k.groups_for(nx, ny));
  }
  const Workgroup& workgroup() const { return workgroup_; }
  // The variant of the last kernel() call ("" before any).
  std::string last_kernel() const { return last_ < 0 ? std::string() : std::string(ids_[last_].name); }

private:
  Context* ctx_;
  KernelId ids_[2];
  SpecConstants constants_[2];
  Workgroup workgroup_;
  MapReads reads_;
  mutable std::optional<TypedKernel<Push>> kernels_[2];
  mutable int last_ = -1;
};

}  // namespace semap::gpu
