#include "gpu/context.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/vk_check.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace semap::gpu {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool has_layer(const char* name) {
  std::uint32_t n = 0;
  SEMAP_VK(vkEnumerateInstanceLayerProperties(&n, nullptr));
  std::vector<VkLayerProperties> layers(n);
  SEMAP_VK(vkEnumerateInstanceLayerProperties(&n, layers.data()));
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool has_instance_extension(const char* name) {
  std::uint32_t n = 0;
  SEMAP_VK(vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr));
  std::vector<VkExtensionProperties> exts(n);
  SEMAP_VK(vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data()));
  return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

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

std::vector<VkQueueFamilyProperties> family_properties(VkPhysicalDevice pd) {
  std::uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &n, families.data());
  return families;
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
  std::uint32_t n = 0;
  SEMAP_VK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
  std::vector<VkPhysicalDevice> pds(n);
  SEMAP_VK(vkEnumeratePhysicalDevices(instance, &n, pds.data()));
  std::vector<DeviceInfo> infos;
  for (std::uint32_t i = 0; i < n; ++i) {
    VkPhysicalDevice pd = pds[i];
    const auto exts = device_extensions(pd);
    const bool has_atomic_float = contains(exts, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);

    VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomic_float{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT};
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
    for (const auto& fam : family_properties(pd)) {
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

    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(pd, &mem);
    for (std::uint32_t h = 0; h < mem.memoryHeapCount; ++h)
      if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
        d.device_local_bytes += mem.memoryHeaps[h].size;
    infos.push_back(d);
  }
  return infos;
}

std::filesystem::path default_pipeline_cache_path() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "semap" / "pipeline-cache.bin";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "semap" / "pipeline-cache.bin";
  return {};
}

Context::Context(const ContextConfig& config)
    : force_staging_(config.force_staging), on_message_(config.on_validation_message) {
  create_instance(config);
  try {
    choose_device(config);
    create_device();
    pipeline_cache_path_ = config.pipeline_cache;
    load_pipeline_cache();
  } catch (...) {
    if (device_) vkDestroyDevice(device_, nullptr);
    if (messenger_) {
      auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
      destroy(instance_, messenger_, nullptr);
    }
    vkDestroyInstance(instance_, nullptr);
    throw;
  }
}

Context::~Context() {
  vkDeviceWaitIdle(device_);
  try {
    save_pipeline_cache();
  } catch (const std::exception&) {
    // A cache that cannot be written only costs compile time on the next start.
  }
  pipeline_cache_.reset();
  vkDestroyDevice(device_, nullptr);
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance_, messenger_, nullptr);
  }
  vkDestroyInstance(instance_, nullptr);
}

VkBool32 Context::on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                   VkDebugUtilsMessageTypeFlagsEXT,
                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* self) {
  auto* ctx = static_cast<Context*>(self);
  std::string msg = data->pMessage ? data->pMessage : "(no message)";
  {
    std::lock_guard lock(ctx->messages_mutex_);
    ctx->messages_.push_back(msg);
  }
  if (ctx->on_message_) ctx->on_message_(msg);
  return VK_FALSE;
}

void Context::create_instance(const ContextConfig& config) {
  validation_ = config.validation || config.synchronization_validation;
  if (validation_ && !has_layer(kValidationLayer))
    throw std::runtime_error(
        "validation requested but VK_LAYER_KHRONOS_validation is not installed "
        "(Debian: apt-get install vulkan-validationlayers)");

  auto app = vk_struct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = "semap";
  app.pEngineName = "semap";
  app.apiVersion = VK_API_VERSION_1_2;

  std::vector<const char*> layers, extensions;
  if (validation_) {
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  const bool portability = has_instance_extension(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
  if (portability) extensions.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);

  auto messenger = vk_struct<VkDebugUtilsMessengerCreateInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
  messenger.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger.pfnUserCallback = &Context::on_debug_message;
  messenger.pUserData = this;

  const VkValidationFeatureEnableEXT sync_feature =
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  auto features = vk_struct<VkValidationFeaturesEXT>(VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT);
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = &sync_feature;
  if (config.synchronization_validation) messenger.pNext = &features;

  auto info = vk_struct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  if (portability) info.flags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
  if (validation_) info.pNext = &messenger;  // also reports instance creation itself
  SEMAP_VK(vkCreateInstance(&info, nullptr, &instance_));

  if (validation_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    messenger.pNext = nullptr;
    SEMAP_VK(create(instance_, &messenger, nullptr, &messenger_));
  }
}

void Context::choose_device(const ContextConfig& config) {
  devices_ = enumerate_devices(instance_);
  if (devices_.empty())
    throw std::runtime_error(
        "no Vulkan device found (for a CPU device: apt-get install mesa-vulkan-drivers)");

  std::string wanted = config.device;
  std::string source = "config device";
  if (wanted.empty()) {
    if (const char* env = std::getenv("SEMAP_DEVICE"); env && *env) {
      wanted = env;
      source = "SEMAP_DEVICE";
    }
  }

  const DeviceInfo* chosen = nullptr;
  if (wanted.empty()) {
    chosen = &*std::max_element(devices_.begin(), devices_.end(),
                                [](const DeviceInfo& a, const DeviceInfo& b) {
                                  return type_rank(a.type) < type_rank(b.type);
                                });
  } else if (std::all_of(wanted.begin(), wanted.end(), [](unsigned char c) { return std::isdigit(c); })) {
    const auto index = std::stoul(wanted);
    if (index >= devices_.size())
      throw std::runtime_error(source + "=" + wanted + " is not a device index; devices:" +
                               device_list(devices_));
    chosen = &devices_[index];
  } else {
    const auto needle = lower(wanted);
    for (const auto& d : devices_)
      if (lower(d.name).find(needle) != std::string::npos) {
        chosen = &d;
        break;
      }
    if (!chosen)
      throw std::runtime_error(source + "='" + wanted + "' matches no Vulkan device; devices:" +
                               device_list(devices_));
  }

  // The features semap cannot run without.
  std::string missing;
  if (!chosen->timeline_semaphores) missing += " timelineSemaphore";
  if (!chosen->push_descriptors) missing += " " VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME;
  if (chosen->compute_queues == 0) missing += " compute queue";
  if (!missing.empty())
    throw std::runtime_error("Vulkan device '" + chosen->name + "' lacks what semap needs:" + missing);

  info_ = *chosen;
  std::uint32_t n = 0;
  SEMAP_VK(vkEnumeratePhysicalDevices(instance_, &n, nullptr));
  std::vector<VkPhysicalDevice> pds(n);
  SEMAP_VK(vkEnumeratePhysicalDevices(instance_, &n, pds.data()));
  physical_ = pds[info_.index];
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  limits_ = props.limits;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
}

void Context::create_device() {
  // Every queue of every compute-capable family; a compute-only family (async compute)
  // sorts first because it leaves the graphics family free for the CNN or the other way round.
  const auto families = family_properties(physical_);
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
  VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomic_float{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT};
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

  auto info = vk_struct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features);
  info.queueCreateInfoCount = static_cast<std::uint32_t>(queue_infos.size());
  info.pQueueCreateInfos = queue_infos.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  SEMAP_VK(vkCreateDevice(physical_, &info, nullptr, &device_));

  for (std::uint32_t f : order) {
    families_.push_back(f);
    for (std::uint32_t i = 0; i < families[f].queueCount; ++i) {
      QueueInfo q;
      q.family = f;
      q.index = i;
      q.flags = families[f].queueFlags;
      q.timestamp_valid_bits = families[f].timestampValidBits;
      vkGetDeviceQueue(device_, f, i, &q.queue);
      queues_.push_back(q);
      queue_mutexes_.push_back(std::make_unique<std::mutex>());
    }
  }

  cmd_push_descriptor_set = reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(
      vkGetDeviceProcAddr(device_, "vkCmdPushDescriptorSetKHR"));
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

void Context::load_pipeline_cache() {
  std::vector<char> data;
  if (!pipeline_cache_path_.empty()) {
    std::ifstream in(pipeline_cache_path_, std::ios::binary);
    if (in) data.assign(std::istreambuf_iterator<char>(in), {});
    // The driver checks the header (vendor, device, cache UUID) and ignores a foreign cache;
    // a short or truncated file is dropped here rather than handed over.
    if (data.size() < 32) data.clear();
  }
  auto info = vk_struct<VkPipelineCacheCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO);
  info.initialDataSize = data.size();
  info.pInitialData = data.empty() ? nullptr : data.data();
  VkPipelineCache cache = VK_NULL_HANDLE;
  if (vkCreatePipelineCache(device_, &info, nullptr, &cache) != VK_SUCCESS) {
    info.initialDataSize = 0;
    info.pInitialData = nullptr;
    SEMAP_VK(vkCreatePipelineCache(device_, &info, nullptr, &cache));
  }
  pipeline_cache_ = Handle<VkPipelineCache>(device_, cache, vkDestroyPipelineCache);
}

void Context::save_pipeline_cache() const {
  if (pipeline_cache_path_.empty() || !pipeline_cache_) return;
  std::size_t size = 0;
  SEMAP_VK(vkGetPipelineCacheData(device_, pipeline_cache_.get(), &size, nullptr));
  std::vector<char> data(size);
  SEMAP_VK(vkGetPipelineCacheData(device_, pipeline_cache_.get(), &size, data.data()));
  std::filesystem::create_directories(pipeline_cache_path_.parent_path());
  const auto tmp = pipeline_cache_path_.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(data.data(), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error("cannot write pipeline cache " + tmp);
  }
  std::filesystem::rename(tmp, pipeline_cache_path_);  // atomic: readers never see half a file
}

std::vector<std::string> Context::validation_messages() const {
  std::lock_guard lock(messages_mutex_);
  return messages_;
}

void Context::clear_validation_messages() {
  std::lock_guard lock(messages_mutex_);
  messages_.clear();
}

}  // namespace semap::gpu
