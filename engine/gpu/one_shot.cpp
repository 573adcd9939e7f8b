#include "gpu/one_shot.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/vk_check.hpp"

namespace semap::gpu {

void full_barrier(VkCommandBuffer cmd) {
  auto barrier = vk_struct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  barrier.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                       VK_PIPELINE_STAGE_ALL_COMMANDS_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1,
                       &barrier, 0, nullptr, 0, nullptr);
}

OneShot::OneShot(Context& ctx) : ctx_(ctx) {
  auto pool = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool.queueFamilyIndex = ctx.queues().front().family;
  VkCommandPool handle = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateCommandPool(ctx.device(), &pool, nullptr, &handle));
  pool_ = Handle<VkCommandPool>(ctx.device(), handle, vkDestroyCommandPool);

  auto alloc = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  alloc.commandPool = handle;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  SEMAP_VK(vkAllocateCommandBuffers(ctx.device(), &alloc, &cmd_));
  auto begin = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  SEMAP_VK(vkBeginCommandBuffer(cmd_, &begin));
  full_barrier(cmd_);  // earlier submissions' writes -> this copy
}

OneShot::~OneShot() = default;  // the pool frees the command buffer

void OneShot::submit_and_wait() {
  full_barrier(cmd_);  // this copy -> host reads and later submissions
  SEMAP_VK(vkEndCommandBuffer(cmd_));
  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VkFence fence = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateFence(ctx_.device(), &fi, nullptr, &fence));
  Handle<VkFence> owned(ctx_.device(), fence, vkDestroyFence);
  auto submit = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  {
    std::lock_guard lock(ctx_.queue_mutex(0));
    SEMAP_VK(vkQueueSubmit(ctx_.queues().front().queue, 1, &submit, fence));
  }
  SEMAP_VK(vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
}

}  // namespace semap::gpu
