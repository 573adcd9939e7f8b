// The SPIR-V of every kernel, compiled from shaders/ at build time and linked in.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace semap::gpu::embedded {

struct EmbeddedKernel {
  std::string_view name;  // "slam/vertex_map" for shaders/slam/vertex_map.comp
  const std::uint32_t* words;
  std::size_t word_count;
  std::span<const std::uint32_t> spec_ids;  // constant_id values its source declares (3 and up)
};

std::span<const EmbeddedKernel> all_kernels();

// The kernel's words; throws naming the kernel (and listing near names) when it is unknown.
std::span<const std::uint32_t> spirv(std::string_view name);
// The specialization-constant ids its source declares; throws like spirv() when unknown.
std::span<const std::uint32_t> spec_ids(std::string_view name);

}  // namespace semap::gpu::embedded
