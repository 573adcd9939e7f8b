#include "gpu/device_choice.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/vk_check.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace semap::gpu {
namespace {

std::vector<std::string> device_extensions(VkPhysicalDevice pd) {
  std::uint32_t n = 0;
  SEMAP_VK(vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr));
  std::vector<VkExtensionProperties> exts(n);
  SEMAP_VK(vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data()));
  std::vector<std::string> names;
  for (const auto& e : exts) names.emplace_back(e.extensionName);
  return names;
}

bool contains(const std::vector<std::string>& v, const char* s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  std::uint32_t n = 0;
  SEMAP_VK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
  std::vector<VkPhysicalDevice> pds(n);
  SEMAP_VK(vkEnumeratePhysicalDevices(instance, &n, pds.data()));
  return pds;
}

// Default preference: discrete > integrated > virtual > cpu > other.
int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string device_list(const std::vector<DeviceInfo>& devices) {
  std::ostringstream out;
  for (const auto& d : devices)
    out << "\n  " << d.index << ": " << d.name << " [" << device_type_name(d.type) << "]";
  if (devices.empty()) out << " (none)";
  return out.str();
}

}  // namespace

const char* device_type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

std::vector<DeviceInfo> enumerate_devices(VkInstance instance) {
  const auto pds = physical_devices(instance);
  std::vector<DeviceInfo> infos;
  for (std::uint32_t i = 0; i < pds.size(); ++i) {
    VkPhysicalDevice pd = pds[i];
    const auto exts = device_extensions(pd);
    const bool has_atomic_float = contains(exts, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);

    auto atomic_float = vk_struct<VkPhysicalDeviceShaderAtomicFloatFeaturesEXT>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT);
    auto f12 = vk_struct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
    auto f11 = vk_struct<VkPhysicalDeviceVulkan11Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES);
    f11.pNext = &f12;
    if (has_atomic_float) f12.pNext = &atomic_float;
    auto features = vk_struct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f11);
    vkGetPhysicalDeviceFeatures2(pd, &features);

    auto subgroup = vk_struct<VkPhysicalDeviceSubgroupProperties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES);
    auto driver = vk_struct<VkPhysicalDeviceDriverProperties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES, &subgroup);
    auto props = vk_struct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver);
    vkGetPhysicalDeviceProperties2(pd, &props);
    const auto& p = props.properties;

    DeviceInfo d;
    d.index = i;
    d.name = p.deviceName;
    d.type = p.deviceType;
    d.api_version = p.apiVersion;
    d.driver = std::string(driver.driverName) + " " + driver.driverInfo;
    for (const auto& fam : queue_family_properties(pd)) {
      if (fam.queueFlags & VK_QUEUE_COMPUTE_BIT) {
        ++d.compute_queue_families;
        d.compute_queues += fam.queueCount;
        d.timestamps = d.timestamps || fam.timestampValidBits > 0;
      }
    }
    d.subgroup_size = subgroup.subgroupSize;
    d.subgroup_arithmetic = (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT) &&
                            (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT);
    d.max_shared_memory = p.limits.maxComputeSharedMemorySize;
    d.max_workgroup_invocations = p.limits.maxComputeWorkGroupInvocations;
    for (int k = 0; k < 3; ++k) d.max_workgroup_size[k] = p.limits.maxComputeWorkGroupSize[k];
    d.max_storage_buffer_range = p.limits.maxStorageBufferRange;
    d.max_push_constants = p.limits.maxPushConstantsSize;
    d.timestamp_period_ns = p.limits.timestampPeriod;
    d.timestamps = d.timestamps && p.limits.timestampComputeAndGraphics;
    d.timeline_semaphores = f12.timelineSemaphore;
    d.push_descriptors = contains(exts, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME);
    d.float_atomic_add = has_atomic_float && atomic_float.shaderBufferFloat32AtomicAdd;
    d.float16 = f12.shaderFloat16 && f11.storageBuffer16BitAccess;
    d.int64_atomics = features.features.shaderInt64 && f12.shaderBufferInt64Atomics;

    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(pd, &mem);
    for (std::uint32_t h = 0; h < mem.memoryHeapCount; ++h)
      if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
        d.device_local_bytes += mem.memoryHeaps[h].size;
    infos.push_back(d);
  }
  return infos;
}

const DeviceInfo& choose_device(const std::vector<DeviceInfo>& devices, const std::string& wanted,
                                const std::string& origin) {
  if (devices.empty())
    throw std::runtime_error(
        "no Vulkan device found (for a CPU device: apt-get install mesa-vulkan-drivers)");

  const DeviceInfo* chosen = nullptr;
  if (wanted.empty()) {
    chosen = &*std::max_element(devices.begin(), devices.end(),
                                [](const DeviceInfo& a, const DeviceInfo& b) {
                                  return type_rank(a.type) < type_rank(b.type);
                                });
  } else if (std::all_of(wanted.begin(), wanted.end(), [](unsigned char c) { return std::isdigit(c); })) {
    const auto index = std::stoul(wanted);
    if (index >= devices.size())
      throw std::runtime_error(origin + "=" + wanted + " is not a device index; devices:" +
                               device_list(devices));
    chosen = &devices[index];
  } else {
    const auto needle = lower(wanted);
    for (const auto& d : devices)
      if (lower(d.name).find(needle) != std::string::npos) {
        chosen = &d;
        break;
      }
    if (!chosen)
      throw std::runtime_error(origin + "='" + wanted + "' matches no Vulkan device; devices:" +
                               device_list(devices));
  }

  // The features semap cannot run without.
  std::string missing;
  if (!chosen->timeline_semaphores) missing += " timelineSemaphore";
  if (!chosen->push_descriptors) missing += " " VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME;
  if (chosen->compute_queues == 0) missing += " compute queue";
  // slam/icp_reduce sums its lanes with subgroupAdd (any subgroup size); every Vulkan 1.1 desktop
  // driver and lavapipe offer subgroup arithmetic in compute shaders.
  if (!chosen->subgroup_arithmetic) missing += " subgroup arithmetic (compute)";
  if (!missing.empty())
    throw std::runtime_error("Vulkan device '" + chosen->name + "' lacks what semap needs:" + missing);
  return *chosen;
}

std::vector<VkQueueFamilyProperties> queue_family_properties(VkPhysicalDevice pd) {
  std::uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
  return families;
}

VkPhysicalDevice physical_device(VkInstance instance, std::uint32_t index) {
  return physical_devices(instance).at(index);
}

}  // namespace semap::gpu
