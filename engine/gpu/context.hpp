// The Vulkan instance, the chosen physical device, its logical device and every
// compute-capable queue it offers. One Context per process is the normal case; tests make
// one with validation and synchronization validation on.
#pragma once

#include "gpu/handle.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace semap::gpu {

struct ContextConfig {
  // Khronos validation layer; synchronization validation additionally checks hazards
  // between dispatches, copies and submissions.
  bool validation = false;
  bool synchronization_validation = false;
  // Device override: an index ("1") or a case-insensitive substring of the device name
  // ("llvmpipe"). Empty: the SEMAP_DEVICE environment variable, else the best device.
  std::string device;
  // Where the pipeline cache is loaded from and saved to; empty disables it.
  std::filesystem::path pipeline_cache;
  // Called for every validation message (warning or error) in addition to collecting it.
  std::function<void(std::string_view)> on_validation_message;
  // Never map device buffers, so host access always goes through staging copies, as on a
  // discrete GPU without host-visible device memory (tests use it to cover that path).
  bool force_staging = false;
};

// $XDG_CACHE_HOME/semap/pipeline-cache.bin (or ~/.cache/...); empty if neither is set.
std::filesystem::path default_pipeline_cache_path();

struct QueueInfo {
  std::uint32_t family = 0;
  std::uint32_t index = 0;  // within the family
  VkQueue queue = VK_NULL_HANDLE;
  VkQueueFlags flags = 0;
  std::uint32_t timestamp_valid_bits = 0;
};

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
  bool subgroup_arithmetic = false;
};

const char* device_type_name(VkPhysicalDeviceType type);

class Context {
public:
  explicit Context(const ContextConfig& config = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkDevice device() const { return device_; }
  const DeviceInfo& info() const { return info_; }
  const std::vector<DeviceInfo>& all_devices() const { return devices_; }
  const VkPhysicalDeviceLimits& limits() const { return limits_; }

  // Compute-capable queues, those of the best compute family first.
  const std::vector<QueueInfo>& queues() const { return queues_; }
  // vkQueueSubmit needs external synchronisation per queue: callers lock this.
  std::mutex& queue_mutex(std::size_t queue) { return *queue_mutexes_[queue]; }
  // True when several queue families are in use (buffers are then shared concurrently).
  bool multiple_families() const { return families_.size() > 1; }
  const std::vector<std::uint32_t>& queue_families() const { return families_; }

  // Memory type for the given requirements: host-visible coherent device memory when
  // `want_host_mapped` and such a type exists, otherwise device-local. -1 if none fits.
  int memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required,
                  VkMemoryPropertyFlags preferred) const;
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_; }

  VkPipelineCache pipeline_cache() const { return pipeline_cache_.get(); }
  void save_pipeline_cache() const;

  // Validation messages collected since the last clear (tests fail on any).
  std::vector<std::string> validation_messages() const;
  void clear_validation_messages();
  bool validation_enabled() const { return validation_; }
  bool force_staging() const { return force_staging_; }

  // Bytes currently allocated from device memory by semap's buffers.
  std::uint64_t allocated_bytes() const { return static_cast<std::uint64_t>(allocated_bytes_.load()); }
  void note_allocation(std::int64_t delta) { allocated_bytes_ += delta; }

  PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;

private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* self);

  void create_instance(const ContextConfig& config);
  void choose_device(const ContextConfig& config);
  void create_device();
  void load_pipeline_cache();

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  DeviceInfo info_;
  std::vector<DeviceInfo> devices_;
  VkPhysicalDeviceLimits limits_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  std::vector<QueueInfo> queues_;
  std::vector<std::unique_ptr<std::mutex>> queue_mutexes_;
  std::vector<std::uint32_t> families_;
  Handle<VkPipelineCache> pipeline_cache_;
  std::filesystem::path pipeline_cache_path_;
  bool validation_ = false;
  bool force_staging_ = false;
  std::function<void(std::string_view)> on_message_;
  mutable std::mutex messages_mutex_;
  std::vector<std::string> messages_;
  std::atomic<std::int64_t> allocated_bytes_{0};
};

// Describes what a device offers, whether or not it was chosen (`semap devices`).
std::vector<DeviceInfo> enumerate_devices(VkInstance instance);

}  // namespace semap::gpu
