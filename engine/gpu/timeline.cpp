#include "gpu/timeline.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/vk_check.hpp"

namespace semap::gpu {

TimelineSemaphore::TimelineSemaphore(Context& ctx, std::uint64_t initial) : device_(ctx.device()) {
  auto type = vk_struct<VkSemaphoreTypeCreateInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO);
  type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
  type.initialValue = initial;
  auto info = vk_struct<VkSemaphoreCreateInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, &type);
  VkSemaphore s = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateSemaphore(device_, &info, nullptr, &s));
  semaphore_ = Handle<VkSemaphore>(device_, s, vkDestroySemaphore);
}

std::uint64_t TimelineSemaphore::value() const {
  std::uint64_t v = 0;
  SEMAP_VK(vkGetSemaphoreCounterValue(device_, semaphore_.get(), &v));
  return v;
}

void TimelineSemaphore::wait(std::uint64_t value) const {
  const VkSemaphore s = semaphore_.get();
  auto info = vk_struct<VkSemaphoreWaitInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO);
  info.semaphoreCount = 1;
  info.pSemaphores = &s;
  info.pValues = &value;
  SEMAP_VK(vkWaitSemaphores(device_, &info, UINT64_MAX));
}

void TimelineSemaphore::signal_from_host(std::uint64_t value) {
  auto info = vk_struct<VkSemaphoreSignalInfo>(VK_STRUCTURE_TYPE_SEMAPHORE_SIGNAL_INFO);
  info.semaphore = semaphore_.get();
  info.value = value;
  SEMAP_VK(vkSignalSemaphore(device_, &info));
}

}  // namespace semap::gpu
