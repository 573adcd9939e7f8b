// Checked Vulkan calls. Every VkResult is checked in every build type: a failure throws an
// error that names the call, the result, and where it was made. Device loss is its own type,
// because a caller can recover from most errors but must rebuild everything after device loss.
#pragma once

#include <vulkan/vulkan_core.h>

#include <stdexcept>
#include <string>

namespace semap::gpu {

class VulkanError : public std::runtime_error {
public:
  VulkanError(std::string call, VkResult result, const char* file, int line);
  VkResult result() const { return result_; }
  const std::string& call() const { return call_; }

private:
  std::string call_;
  VkResult result_;
};

class DeviceLostError : public VulkanError {
public:
  using VulkanError::VulkanError;
};

// Name of a VkResult ("VK_ERROR_OUT_OF_DEVICE_MEMORY").
std::string result_name(VkResult result);

[[noreturn]] void throw_vulkan_error(const char* call, VkResult result, const char* file, int line);

}  // namespace semap::gpu

// Wraps a call returning VkResult; anything but VK_SUCCESS (and the non-error VK_INCOMPLETE
// for enumerations, which callers that care check themselves) throws.
#define SEMAP_VK(call)                                                             \
  do {                                                                             \
    const VkResult semap_vk_result_ = (call);                                      \
    if (semap_vk_result_ != VK_SUCCESS && semap_vk_result_ != VK_INCOMPLETE)       \
      ::semap::gpu::throw_vulkan_error(#call, semap_vk_result_, __FILE__, __LINE__); \
  } while (false)
