// A timeline semaphore: a 64-bit counter the device signals and the host or another queue
// waits on. The scheduler uses one per queue to order SLAM and CNN work across queues.
#pragma once

#include "gpu/context.hpp"

#include <cstdint>

namespace semap::gpu {

class TimelineSemaphore {
public:
  explicit TimelineSemaphore(Context& ctx, std::uint64_t initial = 0);

  VkSemaphore handle() const { return semaphore_.get(); }
  std::uint64_t value() const;                  // current counter on the device
  void wait(std::uint64_t value) const;         // host wait
  void signal_from_host(std::uint64_t value);   // host signal

private:
  VkDevice device_;
  Handle<VkSemaphore> semaphore_;
};

// A point on a timeline: "value reached on semaphore".
struct TimelinePoint {
  const TimelineSemaphore* semaphore = nullptr;
  std::uint64_t value = 0;
};

}  // namespace semap::gpu
