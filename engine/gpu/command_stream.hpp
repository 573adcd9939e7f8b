// Records kernels, copies and fills into one command buffer for one queue and submits it.
// Each recorded command declares which buffers it reads and writes; the stream inserts the
// barriers those declarations need (read-after-write, write-after-read, write-after-write),
// and nothing else, so stage code never writes a barrier by hand.
#pragma once

#include "gpu/buffer.hpp"
#include "gpu/context.hpp"
#include "gpu/dispatch_profile.hpp"
#include "gpu/kernel.hpp"
#include "gpu/timeline.hpp"

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace semap::gpu {

enum class Access : std::uint8_t { read = 1, write = 2, read_write = 3 };

struct BufferUse {
  const Buffer* buffer = nullptr;
  Access access = Access::read;
  std::size_t offset = 0;
  std::size_t bytes = 0;  // 0: from offset to the end
  VkFormat texel_format = VK_FORMAT_UNDEFINED;  // for a texel buffer binding: the view's format
  bool texels_optional = false;                 // gpu::reads_rows: a storage binding takes it as well
};

inline BufferUse reads(const Buffer& b, std::size_t offset = 0, std::size_t bytes = 0) {
  return {&b, Access::read, offset, bytes};
}
// Read through a uniform texel buffer binding (`samplerBuffer`), as texels of `format`
// (VK_FORMAT_R32G32B32A32_SFLOAT for vec4 data, VK_FORMAT_R32_UINT for words, ...).
inline BufferUse reads_texels(const Buffer& b, VkFormat format, std::size_t offset = 0, std::size_t bytes = 0) {
  return {&b, Access::read, offset, bytes, format};
}
// Read as texels of `format` where the kernel's binding is a texel buffer, as a storage buffer
// where it is not: one call site for a kernel's texel variant and its storage variant (the one a
// device gets whose maxTexelBufferElements is below the range; see gpu::texels_fit).
inline BufferUse reads_rows(const Buffer& b, VkFormat format, std::size_t offset = 0, std::size_t bytes = 0) {
  return {&b, Access::read, offset, bytes, format, true};
}
// Whether `bytes` of `format` texels fit one texel buffer view on this device (Vulkan guarantees
// 65,536 texels; lavapipe and desktop GPUs have 2^27 or more).
bool texels_fit(const Context& ctx, VkFormat format, std::size_t bytes);
inline BufferUse writes(Buffer& b, std::size_t offset = 0, std::size_t bytes = 0) {
  return {&b, Access::write, offset, bytes};
}
inline BufferUse reads_writes(Buffer& b, std::size_t offset = 0, std::size_t bytes = 0) {
  return {&b, Access::read_write, offset, bytes};
}

struct StageTime {
  std::string name;
  double ms = 0;
};

using Groups = std::array<std::uint32_t, 3>;

class CommandStream {
public:
  // queue: index into Context::queues(). Up to max_stages timed stages per recording.
  explicit CommandStream(Context& ctx, std::size_t queue = 0, std::uint32_t max_stages = 64);
  ~CommandStream();
  CommandStream(const CommandStream&) = delete;
  CommandStream& operator=(const CommandStream&) = delete;

  // Starts a new recording (waiting for the previous submission first).
  void begin();

  void dispatch(const Kernel& kernel, std::initializer_list<BufferUse> buffers, Groups groups) {
    record_dispatch(kernel, buffers, nullptr, 0, groups, nullptr);
  }
  template <typename Push>
  void dispatch(const TypedKernel<Push>& kernel, std::initializer_list<BufferUse> buffers,
                const Push& push, Groups groups) {
    record_dispatch(kernel, buffers, &push, sizeof(Push), groups, nullptr);
  }
  // Group counts read on the device from `args` (three uint32 at args_offset).
  template <typename Push>
  void dispatch_indirect(const TypedKernel<Push>& kernel, std::initializer_list<BufferUse> buffers,
                         const Push& push, const Buffer& args, std::size_t args_offset = 0) {
    const BufferUse use = reads(args, args_offset, 12);
    record_dispatch(kernel, buffers, &push, sizeof(Push), {}, &use);
  }
  void dispatch(const Kernel& kernel, std::span<const BufferUse> buffers, const void* push,
                std::uint32_t push_bytes, Groups groups) {
    record_dispatch(kernel, buffers, push, push_bytes, groups, nullptr);
  }

  void copy(const Buffer& src, Buffer& dst, std::size_t bytes = 0, std::size_t src_offset = 0,
            std::size_t dst_offset = 0);
  void fill(Buffer& dst, std::uint32_t word, std::size_t offset = 0, std::size_t bytes = 0);

  // The cost of the next dispatch recorded (bytes read and written, flops), for the dispatch
  // profile; it overrides the kernel's per-invocation model. Ignored when nothing profiles.
  void annotate(const DispatchCost& cost) { next_cost_ = cost; }

  // GPU timestamps around a named stage; stages may not nest.
  void begin_stage(std::string name);
  void end_stage();

  void submit(std::span<const TimelinePoint> waits = {}, std::span<const TimelinePoint> signals = {});
  void wait();  // host wait for the last submission; fills timings()
  bool submitted() const { return submitted_; }

  // Stage times of the last completed submission (empty if the queue has no timestamps).
  const std::vector<StageTime>& timings() const { return timings_; }
  std::size_t queue() const { return queue_; }
  VkCommandBuffer cmd() const { return cmd_; }
  std::uint32_t dispatch_count() const { return dispatches_; }

private:
  struct Hazard {
    bool pending_write = false;
    bool pending_read = false;
  };
  void record_dispatch(const Kernel& kernel, std::span<const BufferUse> buffers, const void* push,
                       std::uint32_t push_bytes, Groups groups, const BufferUse* indirect);
  void track(std::span<const BufferUse> uses);
  void barrier();

  Context& ctx_;
  std::size_t queue_;
  Handle<VkCommandPool> pool_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  Handle<VkFence> fence_;
  Handle<VkQueryPool> queries_;
  std::uint32_t max_stages_;
  bool timestamps_;
  bool recording_ = false;
  bool submitted_ = false;
  std::unordered_map<VkBuffer, Hazard> hazards_;
  std::vector<std::string> stage_names_;
  bool stage_open_ = false;
  std::vector<StageTime> timings_;
  std::uint32_t dispatches_ = 0;
  // Dispatch profiling (Context::dispatch_profile): a timestamp pair per dispatch.
  std::optional<DispatchCost> next_cost_;
  DispatchProfile* profile_ = nullptr;  // for this recording
  Handle<VkQueryPool> dispatch_queries_;
  std::uint32_t dispatch_query_pairs_ = 0;
  std::vector<DispatchRecord> profiled_;
};

}  // namespace semap::gpu
