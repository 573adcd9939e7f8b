// The Vulkan instance, and with validation asked for, the Khronos validation layer and a debug
// messenger that collects what it reports (tests fail on any message).
#pragma once

#include <vulkan/vulkan_core.h>

#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace semap::gpu {

struct InstanceConfig {
  bool validation = false;
  // Implies validation; also checks hazards between dispatches, copies and submissions.
  bool synchronization_validation = false;
  // Called for every validation message in addition to collecting it.
  std::function<void(std::string_view)> on_message;
};

class Instance {
public:
  explicit Instance(const InstanceConfig& config);
  ~Instance();
  // Neither copied nor moved: the messenger holds this object's address as its user data.
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance get() const { return instance_; }
  bool validation_enabled() const { return validation_; }

  std::vector<std::string> messages() const;
  void clear_messages();

private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* self);
  void destroy();

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  bool validation_ = false;
  std::function<void(std::string_view)> on_message_;
  mutable std::mutex messages_mutex_;
  std::vector<std::string> messages_;
};

}  // namespace semap::gpu
