// Names of kernels and of their specialization constants as types the build generates
// (gpu/kernel_ids.hpp, from shaders/ by cmake/semap_shaders.cmake): kernels::slam_icp_reduce is
// the kernel of shaders/slam/icp_reduce.comp, kernels::slam_icp_reduce.PHOTO_HUBER its
// `layout(constant_id = 3) const float PHOTO_HUBER`. A misspelt kernel or constant fails the
// build; a constant handed to another kernel than its own fails when the kernel is made.
#pragma once

#include <cstdint>
#include <string_view>

namespace semap::gpu {

struct KernelId {
  std::string_view name;  // "slam/icp_reduce"
};

struct SpecId {
  std::uint32_t id;         // constant_id in the shader
  std::string_view kernel;  // the kernel that declares it
  std::string_view name;    // as declared
};

}  // namespace semap::gpu
