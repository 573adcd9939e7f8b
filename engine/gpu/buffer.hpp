// Device buffers. Memory is host-mapped directly where the device offers host-visible,
// coherent memory (lavapipe, integrated GPUs, resizable BAR); otherwise uploads and
// downloads go through a staging buffer and a one-off copy on the first queue.
#pragma once

#include "gpu/context.hpp"

#include <cstddef>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace semap::gpu {

enum class MemoryUse {
  device,    // read and written by kernels; host access through staging if not mappable
  readback,  // host-visible always (cached where possible): results read every frame
};

class Buffer {
public:
  Buffer() = default;
  Buffer(Context& ctx, std::size_t bytes, std::string name, MemoryUse use = MemoryUse::device);
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  ~Buffer();

  VkBuffer handle() const { return buffer_; }
  std::size_t bytes() const { return bytes_; }
  const std::string& name() const { return name_; }
  bool host_mapped() const { return mapped_ != nullptr; }
  explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

  // Host access; bounds are checked and name the buffer. Callers make sure the device is
  // not using the range (the command stream's wait, or a timeline semaphore).
  void write(std::span<const std::byte> data, std::size_t offset = 0);
  void read(std::span<std::byte> data, std::size_t offset = 0) const;
  // Sets every byte (e.g. 0xFF to poison outputs before a test run).
  void fill_bytes(std::uint8_t value);

  void check_range(std::size_t offset, std::size_t bytes, const char* what) const;

  // A view of bytes [offset, offset + bytes) as texels of `format`, for uniform texel buffer
  // bindings; made on first use and kept until the buffer goes (views are cheap, but not free
  // to make per dispatch). The caller checks the device's texel limits.
  VkBufferView texel_view(VkFormat format, std::size_t offset, std::size_t bytes) const;

private:
  struct TexelView {
    VkFormat format;
    std::size_t offset, bytes;
    VkBufferView view;
  };
  void release();
  void staged_copy(std::size_t offset, std::size_t bytes, bool to_device, void* host) const;

  Context* ctx_ = nullptr;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  std::size_t bytes_ = 0;
  std::size_t allocation_bytes_ = 0;
  void* mapped_ = nullptr;
  bool coherent_ = true;
  std::string name_;
  mutable std::vector<TexelView> views_;
};

// A buffer of `count` elements of a trivially copyable T (laid out as the shader's std430 array).
template <typename T>
class TypedBuffer {
  static_assert(std::is_trivially_copyable_v<T>, "GPU buffers hold trivially copyable data");

public:
  TypedBuffer() = default;
  TypedBuffer(Context& ctx, std::size_t count, std::string name, MemoryUse use = MemoryUse::device)
      : buffer_(ctx, count * sizeof(T), std::move(name), use), count_(count) {}

  std::size_t size() const { return count_; }
  Buffer& raw() { return buffer_; }
  const Buffer& raw() const { return buffer_; }
  operator Buffer&() { return buffer_; }
  operator const Buffer&() const { return buffer_; }

  void upload(std::span<const T> values, std::size_t first = 0) {
    buffer_.write(std::as_bytes(values), first * sizeof(T));
  }
  void download(std::span<T> values, std::size_t first = 0) const {
    buffer_.read(std::as_writable_bytes(values), first * sizeof(T));
  }
  std::vector<T> download() const {
    std::vector<T> values(count_);
    download(values);
    return values;
  }
  void poison() { buffer_.fill_bytes(0xFF); }

private:
  Buffer buffer_;
  std::size_t count_ = 0;
};

}  // namespace semap::gpu
