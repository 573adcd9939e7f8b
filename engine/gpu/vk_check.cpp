#include "gpu/vk_check.hpp"

namespace semap::gpu {

std::string result_name(VkResult result) {
  switch (result) {
#define SEMAP_RESULT_CASE(r) \
  case r:                    \
    return #r;
    SEMAP_RESULT_CASE(VK_SUCCESS)
    SEMAP_RESULT_CASE(VK_NOT_READY)
    SEMAP_RESULT_CASE(VK_TIMEOUT)
    SEMAP_RESULT_CASE(VK_EVENT_SET)
    SEMAP_RESULT_CASE(VK_EVENT_RESET)
    SEMAP_RESULT_CASE(VK_INCOMPLETE)
    SEMAP_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    SEMAP_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    SEMAP_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    SEMAP_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    SEMAP_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    SEMAP_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    SEMAP_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    SEMAP_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    SEMAP_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    SEMAP_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    SEMAP_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    SEMAP_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    SEMAP_RESULT_CASE(VK_ERROR_UNKNOWN)
    SEMAP_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    SEMAP_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    SEMAP_RESULT_CASE(VK_ERROR_FRAGMENTATION)
    SEMAP_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    SEMAP_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    SEMAP_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef SEMAP_RESULT_CASE
    default:
      return "VkResult(" + std::to_string(static_cast<int>(result)) + ")";
  }
}

VulkanError::VulkanError(std::string call, VkResult result, const char* file, int line)
    : std::runtime_error(call + " failed with " + result_name(result) + " at " + file + ":" +
                         std::to_string(line)),
      call_(std::move(call)),
      result_(result) {}

void throw_vulkan_error(const char* call, VkResult result, const char* file, int line) {
  if (result == VK_ERROR_DEVICE_LOST) throw DeviceLostError(call, result, file, line);
  throw VulkanError(call, result, file, line);
}

}  // namespace semap::gpu
