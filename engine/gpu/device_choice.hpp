// What each physical device offers (for `semap devices` and for choosing), and the choice of
// one: by index, by part of its name, or the best kind when nothing was asked for.
#pragma once

#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <string>
#include <vector>

namespace semap::gpu {

// Facts about a physical device that semap cares about, for `semap devices` and for choosing.
struct DeviceInfo {
  std::uint32_t index = 0;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  std::uint32_t api_version = 0;
  std::string driver;
  std::uint32_t compute_queue_families = 0;
  std::uint32_t compute_queues = 0;
  std::uint32_t subgroup_size = 0;
  std::uint32_t max_shared_memory = 0;
  std::uint32_t max_workgroup_invocations = 0;
  std::uint32_t max_workgroup_size[3] = {0, 0, 0};
  std::uint32_t max_storage_buffer_range = 0;
  std::uint32_t max_push_constants = 0;
  std::uint64_t device_local_bytes = 0;
  float timestamp_period_ns = 0;
  bool timestamps = false;
  bool timeline_semaphores = false;
  bool push_descriptors = false;
  bool float_atomic_add = false;  // VK_EXT_shader_atomic_float, buffer float32 add
  bool float16 = false;           // shaderFloat16 + 16-bit storage buffers
  bool int64_atomics = false;     // shaderInt64 + 64-bit buffer atomics (Vulkan 1.2 shaderBufferInt64Atomics)
  bool subgroup_arithmetic = false;
};

const char* device_type_name(VkPhysicalDeviceType type);

// Describes what a device offers, whether or not it was chosen (`semap devices`).
std::vector<DeviceInfo> enumerate_devices(VkInstance instance);

// The device `wanted` names: an index ("1") or a case-insensitive substring of the name
// ("llvmpipe"); empty picks discrete > integrated > virtual > cpu. Throws, listing the devices,
// when nothing matches, and when the chosen one lacks a feature semap needs. `origin` says in
// those errors where `wanted` came from (an option, an environment variable).
const DeviceInfo& choose_device(const std::vector<DeviceInfo>& devices, const std::string& wanted,
                                const std::string& origin);

std::vector<VkQueueFamilyProperties> queue_family_properties(VkPhysicalDevice pd);

// The physical device enumerate_devices described as `index`.
VkPhysicalDevice physical_device(VkInstance instance, std::uint32_t index);

}  // namespace semap::gpu
