#include "gpu/context.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/vk_check.hpp"

#include <algorithm>
#include <stdexcept>

namespace semap::gpu {

Context::Context(const ContextConfig& config)
    : instance_(InstanceConfig{.validation = config.validation,
                               .synchronization_validation = config.synchronization_validation,
                               .on_message = config.on_validation_message}),
      force_staging_(config.force_staging) {
  devices_ = enumerate_devices(instance_.get());
  info_ = choose_device(devices_, config.device, config.device_origin);
  physical_ = gpu::physical_device(instance_.get(), info_.index);
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  limits_ = props.limits;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
  create_device();
  pipeline_cache_.emplace(device(), config.pipeline_cache);
}

Context::~Context() {
  vkDeviceWaitIdle(device());
  try {
    save_pipeline_cache();
  } catch (const std::exception&) {
    // A cache that cannot be written only costs compile time on the next start.
  }
}

void Context::create_device() {
  // Every queue of every compute-capable family; a compute-only family (async compute)
  // sorts first because it leaves the graphics family free for the CNN or the other way round.
  const auto families = queue_family_properties(physical_);
  std::vector<std::uint32_t> order;
  for (std::uint32_t f = 0; f < families.size(); ++f)
    if (families[f].queueFlags & VK_QUEUE_COMPUTE_BIT) order.push_back(f);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const bool ga = families[a].queueFlags & VK_QUEUE_GRAPHICS_BIT;
    const bool gb = families[b].queueFlags & VK_QUEUE_GRAPHICS_BIT;
    return ga > gb;  // the universal (graphics+compute) family first: it is the fastest for compute
  });

  std::vector<std::vector<float>> priorities;
  std::vector<VkDeviceQueueCreateInfo> queue_infos;
  for (std::uint32_t f : order) {
    priorities.emplace_back(families[f].queueCount, 1.0f);
    auto qi = vk_struct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
    qi.queueFamilyIndex = f;
    qi.queueCount = families[f].queueCount;
    qi.pQueuePriorities = priorities.back().data();
    queue_infos.push_back(qi);
  }

  std::vector<const char*> extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
  auto atomic_float = vk_struct<VkPhysicalDeviceShaderAtomicFloatFeaturesEXT>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT);
  auto f12 = vk_struct<VkPhysicalDeviceVulkan12Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
  auto f11 = vk_struct<VkPhysicalDeviceVulkan11Features>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES);
  f11.pNext = &f12;
  f12.timelineSemaphore = VK_TRUE;
  if (info_.float16) {
    f12.shaderFloat16 = VK_TRUE;
    f11.storageBuffer16BitAccess = VK_TRUE;
  }
  if (info_.float_atomic_add) {
    extensions.push_back(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
    atomic_float.shaderBufferFloat32AtomicAdd = VK_TRUE;
    f12.pNext = &atomic_float;
  }
  auto features = vk_struct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f11);
  if (info_.int64_atomics) {  // slam/surfel_splat64
    features.features.shaderInt64 = VK_TRUE;
    f12.shaderBufferInt64Atomics = VK_TRUE;
  }

  auto info = vk_struct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features);
  info.queueCreateInfoCount = static_cast<std::uint32_t>(queue_infos.size());
  info.pQueueCreateInfos = queue_infos.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkDevice device = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateDevice(physical_, &info, nullptr, &device));
  device_.reset(device);

  for (std::uint32_t f : order) {
    families_.push_back(f);
    for (std::uint32_t i = 0; i < families[f].queueCount; ++i) {
      QueueInfo q;
      q.family = f;
      q.index = i;
      q.flags = families[f].queueFlags;
      q.timestamp_valid_bits = families[f].timestampValidBits;
      vkGetDeviceQueue(device, f, i, &q.queue);
      queues_.push_back(q);
      queue_mutexes_.push_back(std::make_unique<std::mutex>());
    }
  }

  cmd_push_descriptor_set = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
      vkGetDeviceProcAddr(device, "vkCmdPushDescriptorSetKHR"));
  if (!cmd_push_descriptor_set)
    throw std::runtime_error("vkCmdPushDescriptorSetKHR not found on " + info_.name);
}

int Context::memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                         VkMemoryPropertyFlags preferred) const {
  int fallback = -1;
  for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    const auto flags = memory_.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    if ((flags & preferred) == preferred) return static_cast<int>(i);
    if (fallback < 0) fallback = static_cast<int>(i);
  }
  return fallback;
}

}  // namespace semap::gpu
