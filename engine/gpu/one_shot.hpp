// A one-off command buffer on the first queue, for staging copies and set-up work outside
// the per-frame streams. It orders itself against all earlier and later device work with
// full barriers, so it is correct anywhere but not fast: never use it per frame.
#pragma once

#include "gpu/context.hpp"

namespace semap::gpu {

class OneShot {
public:
  explicit OneShot(Context& ctx);
  ~OneShot();
  OneShot(const OneShot&) = delete;
  OneShot& operator=(const OneShot&) = delete;

  VkCommandBuffer cmd() const { return cmd_; }
  void submit_and_wait();

private:
  Context& ctx_;
  Handle<VkCommandPool> pool_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
};

// Full memory barrier: every earlier write is visible to every later access, host included.
void full_barrier(VkCommandBuffer cmd);

}  // namespace semap::gpu
