#include "gpu/command_stream.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/one_shot.hpp"
#include "gpu/vk_check.hpp"

#include <stdexcept>

namespace semap::gpu {
namespace {

constexpr VkPipelineStageFlags kWorkStages =
    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
constexpr VkAccessFlags kWrites = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
constexpr VkAccessFlags kAll = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                               VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT |
                               VK_ACCESS_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_UNIFORM_READ_BIT;


// Bytes per texel of the formats texel buffer bindings use.
std::size_t texel_bytes(VkFormat format, const std::string& kernel, std::size_t binding) {
  switch (format) {
    case VK_FORMAT_R32G32B32A32_SFLOAT:
    case VK_FORMAT_R32G32B32A32_UINT:
    case VK_FORMAT_R32G32B32A32_SINT: return 16;
    case VK_FORMAT_R32G32_SFLOAT:
    case VK_FORMAT_R32G32_UINT: return 8;
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SINT:
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_UINT: return 4;
    default:
      throw std::invalid_argument("kernel '" + kernel + "': binding " + std::to_string(binding) +
                                  ": texel format " + std::to_string(int(format)) + " is not one semap binds");
  }
}
}  // namespace

bool texels_fit(const Context& ctx, VkFormat format, std::size_t bytes) {
  return bytes / texel_bytes(format, "texels_fit", 0) <= ctx.limits().maxTexelBufferElements;
}

CommandStream::CommandStream(Context& ctx, std::size_t queue, std::uint32_t max_stages)
    : ctx_(ctx), queue_(queue), max_stages_(max_stages) {
  if (queue >= ctx.queues().size())
    throw std::invalid_argument("command stream: queue " + std::to_string(queue) + " of " +
                                std::to_string(ctx.queues().size()));
  const VkDevice dev = ctx.device();
  auto pi = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  pi.queueFamilyIndex = ctx.queues()[queue].family;
  VkCommandPool pool = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateCommandPool(dev, &pi, nullptr, &pool));
  pool_ = Handle<VkCommandPool>(dev, pool, vkDestroyCommandPool);

  auto ai = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  ai.commandPool = pool;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  SEMAP_VK(vkAllocateCommandBuffers(dev, &ai, &cmd_));

  auto fi = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VkFence fence = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateFence(dev, &fi, nullptr, &fence));
  fence_ = Handle<VkFence>(dev, fence, vkDestroyFence);

  timestamps_ = ctx.queues()[queue].timestamp_valid_bits > 0 && max_stages > 0;
  if (timestamps_) {
    auto qi = vk_struct<VkQueryPoolCreateInfo>(VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO);
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = 2 * max_stages;
    VkQueryPool qp = VK_NULL_HANDLE;
    SEMAP_VK(vkCreateQueryPool(dev, &qi, nullptr, &qp));
    queries_ = Handle<VkQueryPool>(dev, qp, vkDestroyQueryPool);
  }
}

CommandStream::~CommandStream() {
  // The pool (and with it the command buffer) may only go once the device is done with it.
  if (submitted_) {
    const VkFence fence = fence_.get();
    vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, UINT64_MAX);
  }
}

void CommandStream::begin() {
  if (submitted_) wait();
  SEMAP_VK(vkResetCommandPool(ctx_.device(), pool_.get(), 0));
  auto bi = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  SEMAP_VK(vkBeginCommandBuffer(cmd_, &bi));
  recording_ = true;
  hazards_.clear();
  stage_names_.clear();
  stage_open_ = false;
  dispatches_ = 0;
  if (timestamps_) vkCmdResetQueryPool(cmd_, queries_.get(), 0, 2 * max_stages_);
  next_cost_.reset();
  profiled_.clear();
  profile_ = timestamps_ ? ctx_.dispatch_profile() : nullptr;
  if (profile_) {
    if (!dispatch_queries_) {
      dispatch_query_pairs_ = 4096;
      auto qi = vk_struct<VkQueryPoolCreateInfo>(VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO);
      qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
      qi.queryCount = 2 * dispatch_query_pairs_;
      VkQueryPool qp = VK_NULL_HANDLE;
      SEMAP_VK(vkCreateQueryPool(ctx_.device(), &qi, nullptr, &qp));
      dispatch_queries_ = Handle<VkQueryPool>(ctx_.device(), qp, vkDestroyQueryPool);
    }
    vkCmdResetQueryPool(cmd_, dispatch_queries_.get(), 0, 2 * dispatch_query_pairs_);
  }
  // Earlier submissions on this queue wrote buffers this recording may read or overwrite:
  // submission order alone gives no memory dependency, this barrier does.
  barrier();
}

void CommandStream::barrier() {
  auto b = vk_struct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  b.srcAccessMask = kWrites;
  b.dstAccessMask = kAll;
  vkCmdPipelineBarrier(cmd_, kWorkStages, kWorkStages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1,
                       &b, 0, nullptr, 0, nullptr);
  hazards_.clear();
}

void CommandStream::track(std::span<const BufferUse> uses) {
  bool needed = false;
  for (const auto& u : uses) {
    const auto it = hazards_.find(u.buffer->handle());
    if (it == hazards_.end()) continue;
    const bool writes = static_cast<std::uint8_t>(u.access) & 2;
    if (it->second.pending_write || (writes && it->second.pending_read)) needed = true;
  }
  // One global barrier resolves every pending hazard at once: all our work runs in the
  // compute and transfer stages, so ordering those stages orders everything recorded so far.
  if (needed) barrier();
  for (const auto& u : uses) {
    auto& h = hazards_[u.buffer->handle()];
    if (static_cast<std::uint8_t>(u.access) & 1) h.pending_read = true;
    if (static_cast<std::uint8_t>(u.access) & 2) h.pending_write = true;
  }
}

void CommandStream::record_dispatch(const Kernel& kernel, std::span<const BufferUse> buffers,
                                    const void* push, std::uint32_t push_bytes, Groups groups,
                                    const BufferUse* indirect) {
  if (!recording_) throw std::logic_error("dispatch of '" + kernel.name() + "' outside begin()/submit()");
  if (buffers.size() != kernel.bindings())
    throw std::invalid_argument("kernel '" + kernel.name() + "' has " +
                                std::to_string(kernel.bindings()) + " bindings, given " +
                                std::to_string(buffers.size()));
  if (push_bytes != kernel.push_bytes())
    throw std::invalid_argument("kernel '" + kernel.name() + "' takes " +
                                std::to_string(kernel.push_bytes()) + " bytes of push constants, given " +
                                std::to_string(push_bytes));

  std::vector<VkDescriptorBufferInfo> infos(buffers.size());
  std::vector<VkBufferView> views(buffers.size(), VK_NULL_HANDLE);
  std::vector<VkWriteDescriptorSet> writes(buffers.size());
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const auto& u = buffers[i];
    if (!u.buffer || !*u.buffer)
      throw std::invalid_argument("kernel '" + kernel.name() + "': binding " + std::to_string(i) + " is empty");
    const bool uniform = kernel.uniform_binding(static_cast<std::uint32_t>(i));
    const bool texel = kernel.texel_binding(static_cast<std::uint32_t>(i));
    if (texel != (u.texel_format != VK_FORMAT_UNDEFINED) && !(u.texels_optional && !texel))
      throw std::invalid_argument("kernel '" + kernel.name() + "': binding " + std::to_string(i) + " ('" +
                                  u.buffer->name() + "') " +
                                  (texel ? "is a texel buffer: bind it with gpu::reads_texels and a format"
                                         : "is not a texel buffer, but a texel format was given"));
    const std::size_t texel_size = texel ? texel_bytes(u.texel_format, kernel.name(), i) : 0;
    const std::size_t max_range = texel     ? std::size_t{ctx_.limits().maxTexelBufferElements} * texel_size
                                  : uniform ? ctx_.limits().maxUniformBufferRange
                                            : ctx_.limits().maxStorageBufferRange;
    const std::size_t alignment = texel     ? ctx_.limits().minTexelBufferOffsetAlignment
                                  : uniform ? ctx_.limits().minUniformBufferOffsetAlignment
                                            : ctx_.limits().minStorageBufferOffsetAlignment;
    const std::size_t bytes = u.bytes ? u.bytes : u.buffer->bytes() - std::min(u.offset, u.buffer->bytes());
    if (texel && bytes % texel_size != 0)
      throw std::invalid_argument("kernel '" + kernel.name() + "': binding " + std::to_string(i) + " ('" +
                                  u.buffer->name() + "') spans " + std::to_string(bytes) +
                                  " bytes, not whole texels of " + std::to_string(texel_size));
    u.buffer->check_range(u.offset, bytes, ("binding " + std::to_string(i) + " of '" + kernel.name() + "'").c_str());
    if (bytes > max_range)
      throw std::invalid_argument("kernel '" + kernel.name() + "': binding " + std::to_string(i) + " ('" +
                                  u.buffer->name() + "') spans " + std::to_string(bytes) +
                                  " bytes, over the device's maximum range " + std::to_string(max_range));
    if (u.offset % alignment != 0)
      throw std::invalid_argument("kernel '" + kernel.name() + "': binding " + std::to_string(i) +
                                  " offset " + std::to_string(u.offset) + " is not aligned");
    infos[i] = {u.buffer->handle(), u.offset, bytes};
    writes[i] = vk_struct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
    writes[i].dstBinding = static_cast<std::uint32_t>(i);
    writes[i].descriptorCount = 1;
    if (texel) {
      views[i] = u.buffer->texel_view(u.texel_format, u.offset, bytes);
      writes[i].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
      writes[i].pTexelBufferView = &views[i];
    } else {
      writes[i].descriptorType = uniform ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[i].pBufferInfo = &infos[i];
    }
  }
  if (indirect) {
    std::vector<BufferUse> all(buffers.begin(), buffers.end());
    all.push_back(*indirect);
    track(all);
  } else {
    track(buffers);
  }
  vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.pipeline());
  if (!writes.empty())
    ctx_.cmd_push_descriptor_set(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, kernel.layout(), 0,
                                 static_cast<std::uint32_t>(writes.size()), writes.data());
  if (push_bytes) vkCmdPushConstants(cmd_, kernel.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes, push);
  if (!indirect) {
    const auto& lim = ctx_.limits().maxComputeWorkGroupCount;
    if (groups[0] > lim[0] || groups[1] > lim[1] || groups[2] > lim[2])
      throw std::invalid_argument("kernel '" + kernel.name() + "': group count over the device limit");
    if (groups[0] == 0 || groups[1] == 0 || groups[2] == 0) {  // nothing to do
      next_cost_.reset();
      return;
    }
  }
  const bool profiled = profile_ && profiled_.size() < dispatch_query_pairs_;
  if (profiled) {
    DispatchRecord r;
    r.stage = stage_open_ ? stage_names_.back() : std::string();
    r.kernel = kernel.name();
    r.invocations = indirect ? 0 : std::uint64_t{groups[0]} * groups[1] * groups[2] * kernel.workgroup().invocations();
    if (next_cost_) {
      r.cost = *next_cost_;
      r.cost_source = "annotated";
    } else if (kernel.cost() && r.invocations) {
      const auto& c = *kernel.cost();
      const double n = double(r.invocations);
      r.cost = {c.read_bytes * n, c.written_bytes * n, c.flops * n, c.flops_known};
      r.cost_source = "kernel model";
    } else {
      for (std::size_t i = 0; i < buffers.size(); ++i) {
        const double bytes = double(infos[i].range);
        if (static_cast<std::uint8_t>(buffers[i].access) & 1) r.cost.read_bytes += bytes;
        if (static_cast<std::uint8_t>(buffers[i].access) & 2) r.cost.written_bytes += bytes;
      }
    }
    const auto q = 2 * static_cast<std::uint32_t>(profiled_.size());
    profiled_.push_back(std::move(r));
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, dispatch_queries_.get(), q);
  }
  next_cost_.reset();
  if (indirect) vkCmdDispatchIndirect(cmd_, indirect->buffer->handle(), indirect->offset);
  else vkCmdDispatch(cmd_, groups[0], groups[1], groups[2]);
  if (profiled)
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, dispatch_queries_.get(),
                        2 * static_cast<std::uint32_t>(profiled_.size() - 1) + 1);
  ++dispatches_;
}

void CommandStream::copy(const Buffer& src, Buffer& dst, std::size_t bytes, std::size_t src_offset,
                         std::size_t dst_offset) {
  if (!recording_) throw std::logic_error("copy outside begin()/submit()");
  if (bytes == 0) bytes = src.bytes() - src_offset;
  src.check_range(src_offset, bytes, "copy source");
  dst.check_range(dst_offset, bytes, "copy destination");
  const BufferUse uses[] = {reads(src, src_offset, bytes), writes(dst, dst_offset, bytes)};
  track(uses);
  VkBufferCopy region{src_offset, dst_offset, bytes};
  vkCmdCopyBuffer(cmd_, src.handle(), dst.handle(), 1, &region);
}

void CommandStream::fill(Buffer& dst, std::uint32_t word, std::size_t offset, std::size_t bytes) {
  if (!recording_) throw std::logic_error("fill outside begin()/submit()");
  if (bytes == 0) bytes = dst.bytes() - offset;
  dst.check_range(offset, bytes, "fill");
  if (offset % 4 || bytes % 4) throw std::invalid_argument("fill of '" + dst.name() + "': not word aligned");
  const BufferUse uses[] = {writes(dst, offset, bytes)};
  track(uses);
  vkCmdFillBuffer(cmd_, dst.handle(), offset, bytes, word);
}

void CommandStream::begin_stage(std::string name) {
  if (stage_open_) throw std::logic_error("stage '" + name + "' begun inside stage '" + stage_names_.back() + "'");
  if (stage_names_.size() >= max_stages_) throw std::length_error("too many timed stages in one recording");
  stage_names_.push_back(std::move(name));
  stage_open_ = true;
  if (timestamps_)
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_.get(),
                        2 * static_cast<std::uint32_t>(stage_names_.size() - 1));
}

void CommandStream::end_stage() {
  if (!stage_open_) throw std::logic_error("end_stage without begin_stage");
  stage_open_ = false;
  if (timestamps_)
    vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_.get(),
                        2 * static_cast<std::uint32_t>(stage_names_.size() - 1) + 1);
}

void CommandStream::submit(std::span<const TimelinePoint> waits, std::span<const TimelinePoint> signals) {
  if (!recording_) throw std::logic_error("submit without begin()");
  if (stage_open_) end_stage();
  // Everything written here -> host reads after wait() and later recordings' first use.
  auto b = vk_struct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  b.srcAccessMask = kWrites;
  b.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd_, kWorkStages, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &b, 0, nullptr, 0, nullptr);
  SEMAP_VK(vkEndCommandBuffer(cmd_));
  recording_ = false;

  std::vector<VkSemaphore> wait_sems, signal_sems;
  std::vector<std::uint64_t> wait_values, signal_values;
  std::vector<VkPipelineStageFlags> wait_stages;
  for (const auto& w : waits) {
    wait_sems.push_back(w.semaphore->handle());
    wait_values.push_back(w.value);
    wait_stages.push_back(kWorkStages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT);
  }
  for (const auto& s : signals) {
    signal_sems.push_back(s.semaphore->handle());
    signal_values.push_back(s.value);
  }
  auto ti = vk_struct<VkTimelineSemaphoreSubmitInfo>(VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO);
  ti.waitSemaphoreValueCount = static_cast<std::uint32_t>(wait_values.size());
  ti.pWaitSemaphoreValues = wait_values.data();
  ti.signalSemaphoreValueCount = static_cast<std::uint32_t>(signal_values.size());
  ti.pSignalSemaphoreValues = signal_values.data();
  auto si = vk_struct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO, &ti);
  si.waitSemaphoreCount = static_cast<std::uint32_t>(wait_sems.size());
  si.pWaitSemaphores = wait_sems.data();
  si.pWaitDstStageMask = wait_stages.data();
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  si.signalSemaphoreCount = static_cast<std::uint32_t>(signal_sems.size());
  si.pSignalSemaphores = signal_sems.data();
  const VkFence fence = fence_.get();
  SEMAP_VK(vkResetFences(ctx_.device(), 1, &fence));
  {
    std::lock_guard lock(ctx_.queue_mutex(queue_));
    SEMAP_VK(vkQueueSubmit(ctx_.queues()[queue_].queue, 1, &si, fence));
  }
  submitted_ = true;
}

void CommandStream::wait() {
  if (!submitted_) return;
  const VkFence fence = fence_.get();
  SEMAP_VK(vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
  submitted_ = false;
  timings_.clear();
  if (!timestamps_) return;
  const std::uint32_t bits = ctx_.queues()[queue_].timestamp_valid_bits;
  const std::uint64_t mask = bits >= 64 ? ~0ull : (1ull << bits) - 1;
  const double period_ms = ctx_.limits().timestampPeriod * 1e-6;
  if (profile_ && !profiled_.empty()) {
    const auto m = static_cast<std::uint32_t>(profiled_.size());
    std::vector<std::uint64_t> ticks(2 * m);
    SEMAP_VK(vkGetQueryPoolResults(ctx_.device(), dispatch_queries_.get(), 0, 2 * m, ticks.size() * 8, ticks.data(), 8,
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (std::uint32_t i = 0; i < m; ++i)
      profiled_[i].ms = double(((ticks[2 * i + 1] & mask) - (ticks[2 * i] & mask)) & mask) * period_ms;
    profile_->add(std::move(profiled_));
    profiled_.clear();
  }
  if (stage_names_.empty()) return;
  const auto n = static_cast<std::uint32_t>(stage_names_.size());
  std::vector<std::uint64_t> ticks(2 * n);
  SEMAP_VK(vkGetQueryPoolResults(ctx_.device(), queries_.get(), 0, 2 * n, ticks.size() * 8, ticks.data(), 8,
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint64_t dt = ((ticks[2 * i + 1] & mask) - (ticks[2 * i] & mask)) & mask;
    timings_.push_back({stage_names_[i], static_cast<double>(dt) * period_ms});
  }
}

}  // namespace semap::gpu
