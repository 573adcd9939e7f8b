// A compute pipeline built from an embedded kernel. The descriptor layout (storage buffers
// at set 0, bindings 0..n-1) is read from the SPIR-V itself, so host and shader cannot
// disagree on the binding count; push-constant sizes are checked at compile time through
// TypedKernel. Kernels are named by generated ids (gpu/kernel_ids.hpp), so a misspelt name fails
// the build. Workgroup sizes are specialization constants 0..2 (local_size_*_id), so they come
// from the device, never hard-coded; a kernel's own constants (ids from 3) are set by name.
#pragma once

#include "gpu/context.hpp"
#include "gpu/dispatch_profile.hpp"
#include "gpu/kernel_id.hpp"
#include "gpu/kernel_ids.hpp"  // generated: kernels::<stage>_<name>

#include <array>
#include <bit>
#include <optional>
#include <span>
#include <type_traits>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace semap::gpu {

// A kernel's specialization constants by name (ids 0..2 are the workgroup size, set by Kernel):
//   SpecConstants().set(kernels::slam_icp_reduce.PHOTO_HUBER, 0.1f)
class SpecConstants {
public:
  SpecConstants& set(SpecId id, std::uint32_t v) { return put(id, v); }
  SpecConstants& set(SpecId id, int v) { return put(id, static_cast<std::uint32_t>(v)); }
  SpecConstants& set(SpecId id, float v) { return put(id, std::bit_cast<std::uint32_t>(v)); }
  struct Entry {
    SpecId id;
    std::uint32_t word;
  };
  const std::vector<Entry>& entries() const { return entries_; }

private:
  SpecConstants& put(SpecId id, std::uint32_t word) {
    entries_.push_back({id, word});
    return *this;
  }
  std::vector<Entry> entries_;
};

struct Workgroup {
  std::uint32_t x = 64, y = 1, z = 1;
  std::uint32_t invocations() const { return x * y * z; }
};

// What the SPIR-V declares, read without a reflection library: a handful of decorations.
struct KernelInterface {
  std::uint32_t bindings = 0;
  bool has_push_constants = false;
  std::vector<std::uint32_t> spec_ids;
  std::vector<bool> uniform;  // per binding: a uniform buffer (else a storage buffer)
  std::vector<bool> texel;    // per binding: a uniform texel buffer (`samplerBuffer` / `usamplerBuffer`)
};
KernelInterface reflect(std::span<const std::uint32_t> spirv, std::string_view name);

class Kernel {
public:
  Kernel(Context& ctx, KernelId kernel, std::uint32_t push_bytes, Workgroup workgroup,
         const SpecConstants& constants = {});

  const std::string& name() const { return name_; }
  std::uint32_t bindings() const { return interface_.bindings; }
  // Binding b is a uniform buffer (`uniform` block in GLSL) rather than a storage buffer.
  bool uniform_binding(std::uint32_t b) const { return b < interface_.uniform.size() && interface_.uniform[b]; }
  // Binding b is a uniform texel buffer (`samplerBuffer` in GLSL): bound through a buffer view
  // whose format the dispatch names (gpu::reads_texels). On llvmpipe its fetches gather, where a
  // storage-buffer load loops over the SIMD lanes (benchmarks/gpu/texel_gather_probe).
  bool texel_binding(std::uint32_t b) const { return b < interface_.texel.size() && interface_.texel[b]; }
  std::uint32_t push_bytes() const { return push_bytes_; }
  const Workgroup& workgroup() const { return workgroup_; }
  VkPipeline pipeline() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }

  // Groups covering an nx × ny × nz grid of invocations.
  std::array<std::uint32_t, 3> groups_for(std::uint32_t nx, std::uint32_t ny = 1,
                                          std::uint32_t nz = 1) const;

  // The kernel's cost model per invocation (bytes read and written, flops), for the dispatch
  // profile's roofline table (gpu/dispatch_profile.hpp); none: the bindings' ranges are used.
  void set_cost(const DispatchCost& per_invocation) { cost_ = per_invocation; }
  const std::optional<DispatchCost>& cost() const { return cost_; }

private:
  std::string name_;
  std::uint32_t push_bytes_;
  Workgroup workgroup_;
  KernelInterface interface_;
  Handle<VkShaderModule> module_;
  Handle<VkDescriptorSetLayout> set_layout_;
  Handle<VkPipelineLayout> layout_;
  Handle<VkPipeline> pipeline_;
  std::optional<DispatchCost> cost_;
};

// A kernel whose push constants are the struct Push (declared once in a shared header).
template <typename Push>
class TypedKernel : public Kernel {
  static_assert(std::is_trivially_copyable_v<Push>, "push constants are plain data");
  static_assert(sizeof(Push) % 4 == 0, "push constants are whole 32-bit words");
  static_assert(sizeof(Push) <= 128, "Vulkan guarantees 128 bytes of push constants");

public:
  TypedKernel(Context& ctx, KernelId kernel, Workgroup workgroup, const SpecConstants& constants = {})
      : Kernel(ctx, kernel, sizeof(Push), workgroup, constants) {}
};

struct NoPush {};  // for kernels without push constants; TypedKernel<NoPush> is not used

}  // namespace semap::gpu

namespace semap::gpu {
// Default workgroups from the device: a multiple of the subgroup size (lavapipe: 8, NVIDIA: 32,
// AMD: 64), 64 invocations where the subgroup allows, 2-D tiles for images.
Workgroup linear_workgroup(const Context& ctx);
Workgroup image_workgroup(const Context& ctx);
}  // namespace semap::gpu
