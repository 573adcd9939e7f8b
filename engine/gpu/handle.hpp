// Move-only ownership of one Vulkan handle created from a VkDevice. Stage code never calls
// vkDestroy* itself: it holds Handle<T> members and lets them go out of scope.
#pragma once

#include <vulkan/vulkan_core.h>

#include <utility>

namespace semap::gpu {

template <typename T>
class Handle {
public:
  using Destroy = void (*)(VkDevice, T, const VkAllocationCallbacks*);

  Handle() = default;
  Handle(VkDevice device, T handle, Destroy destroy)
      : device_(device), handle_(handle), destroy_(destroy) {}
  Handle(Handle&& other) noexcept { *this = std::move(other); }
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      device_ = std::exchange(other.device_, VK_NULL_HANDLE);
      handle_ = std::exchange(other.handle_, T{VK_NULL_HANDLE});
      destroy_ = std::exchange(other.destroy_, nullptr);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  void reset() {
    if (handle_ != T{VK_NULL_HANDLE} && destroy_) destroy_(device_, handle_, nullptr);
    handle_ = T{VK_NULL_HANDLE};
  }
  T get() const { return handle_; }
  explicit operator bool() const { return handle_ != T{VK_NULL_HANDLE}; }

private:
  VkDevice device_ = VK_NULL_HANDLE;
  T handle_{VK_NULL_HANDLE};
  Destroy destroy_ = nullptr;
};

}  // namespace semap::gpu
