#include "gpu/buffer.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/one_shot.hpp"
#include "gpu/vk_check.hpp"

#include <utility>

namespace semap::gpu {

Buffer::Buffer(Context& ctx, std::size_t bytes, std::string name, MemoryUse use)
    : ctx_(&ctx), bytes_(bytes), name_(std::move(name)) {
  if (bytes == 0) throw std::invalid_argument("buffer '" + name_ + "': size 0");
  auto info = vk_struct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  info.size = bytes;
  info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT |
               VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
               VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
  const auto& families = ctx.queue_families();
  if (families.size() > 1) {
    // SLAM and CNN queues may come from different families: share without ownership transfers.
    info.sharingMode = VK_SHARING_MODE_CONCURRENT;
    info.queueFamilyIndexCount = static_cast<std::uint32_t>(families.size());
    info.pQueueFamilyIndices = families.data();
  }
  SEMAP_VK(vkCreateBuffer(ctx.device(), &info, nullptr, &buffer_));

  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(ctx.device(), buffer_, &req);
  const VkMemoryPropertyFlags mappable =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  int type = -1;
  if (use == MemoryUse::readback) {
    type = ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT,
                           VK_MEMORY_PROPERTY_HOST_CACHED_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  } else {
    // Device-local and mappable wins (no staging); else device-local alone.
    type = ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | mappable, 0);
    if (type < 0)
      type = ctx.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
  }
  if (type < 0) {
    vkDestroyBuffer(ctx.device(), buffer_, nullptr);
    throw std::runtime_error("buffer '" + name_ + "': no suitable memory type");
  }
  auto alloc = vk_struct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = static_cast<std::uint32_t>(type);
  const VkResult r = vkAllocateMemory(ctx.device(), &alloc, nullptr, &memory_);
  if (r != VK_SUCCESS) {
    vkDestroyBuffer(ctx.device(), buffer_, nullptr);
    buffer_ = VK_NULL_HANDLE;
    throw_vulkan_error(("vkAllocateMemory for buffer '" + name_ + "' (" +
                        std::to_string(req.size) + " bytes)").c_str(),
                       r, __FILE__, __LINE__);
  }
  allocation_bytes_ = req.size;
  ctx.note_allocation(static_cast<std::int64_t>(req.size));
  SEMAP_VK(vkBindBufferMemory(ctx.device(), buffer_, memory_, 0));

  const auto flags = ctx.memory_properties().memoryTypes[type].propertyFlags;
  const bool staged = use == MemoryUse::device && ctx.force_staging();
  if ((flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) && !staged) {
    coherent_ = flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    SEMAP_VK(vkMapMemory(ctx.device(), memory_, 0, VK_WHOLE_SIZE, 0, &mapped_));
  }
}

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    ctx_ = std::exchange(other.ctx_, nullptr);
    buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    bytes_ = std::exchange(other.bytes_, 0);
    allocation_bytes_ = std::exchange(other.allocation_bytes_, 0);
    mapped_ = std::exchange(other.mapped_, nullptr);
    coherent_ = other.coherent_;
    name_ = std::move(other.name_);
    views_ = std::exchange(other.views_, {});
  }
  return *this;
}

Buffer::~Buffer() { release(); }

void Buffer::release() {
  if (!ctx_) return;
  for (const TexelView& v : views_) vkDestroyBufferView(ctx_->device(), v.view, nullptr);
  views_.clear();
  if (buffer_) vkDestroyBuffer(ctx_->device(), buffer_, nullptr);
  if (memory_) {
    vkFreeMemory(ctx_->device(), memory_, nullptr);  // unmaps implicitly
    ctx_->note_allocation(-static_cast<std::int64_t>(allocation_bytes_));
  }
  buffer_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  mapped_ = nullptr;
  ctx_ = nullptr;
}

VkBufferView Buffer::texel_view(VkFormat format, std::size_t offset, std::size_t bytes) const {
  for (const TexelView& v : views_)
    if (v.format == format && v.offset == offset && v.bytes == bytes) return v.view;
  check_range(offset, bytes, "texel view");
  auto info = vk_struct<VkBufferViewCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO);
  info.buffer = buffer_;
  info.format = format;
  info.offset = offset;
  info.range = bytes;
  VkBufferView view = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateBufferView(ctx_->device(), &info, nullptr, &view));
  views_.push_back({format, offset, bytes, view});
  return view;
}

void Buffer::check_range(std::size_t offset, std::size_t bytes, const char* what) const {
  if (offset > bytes_ || bytes > bytes_ - offset)
    throw std::out_of_range(std::string(what) + " of buffer '" + name_ + "': bytes [" +
                            std::to_string(offset) + ", " + std::to_string(offset + bytes) +
                            ") outside its " + std::to_string(bytes_) + " bytes");
}

void Buffer::write(std::span<const std::byte> data, std::size_t offset) {
  check_range(offset, data.size(), "write");
  if (data.empty()) return;
  if (mapped_) {
    std::memcpy(static_cast<std::byte*>(mapped_) + offset, data.data(), data.size());
    if (!coherent_) {
      VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, memory_, 0, VK_WHOLE_SIZE};
      SEMAP_VK(vkFlushMappedMemoryRanges(ctx_->device(), 1, &range));
    }
    return;
  }
  staged_copy(offset, data.size(), true, const_cast<std::byte*>(data.data()));
}

void Buffer::read(std::span<std::byte> data, std::size_t offset) const {
  check_range(offset, data.size(), "read");
  if (data.empty()) return;
  if (mapped_) {
    if (!coherent_) {
      VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, memory_, 0, VK_WHOLE_SIZE};
      SEMAP_VK(vkInvalidateMappedMemoryRanges(ctx_->device(), 1, &range));
    }
    std::memcpy(data.data(), static_cast<const std::byte*>(mapped_) + offset, data.size());
    return;
  }
  staged_copy(offset, data.size(), false, data.data());
}

void Buffer::fill_bytes(std::uint8_t value) {
  if (mapped_) {
    std::memset(mapped_, value, bytes_);
    return;
  }
  const std::uint32_t word = 0x01010101u * value;
  OneShot once(*ctx_);
  vkCmdFillBuffer(once.cmd(), buffer_, 0, VK_WHOLE_SIZE, word);
  once.submit_and_wait();
}

void Buffer::staged_copy(std::size_t offset, std::size_t bytes, bool to_device, void* host) const {
  Buffer staging(*ctx_, bytes, name_ + " (staging)", MemoryUse::readback);
  if (to_device) staging.write({static_cast<const std::byte*>(host), bytes});
  OneShot once(*ctx_);
  VkBufferCopy region{};
  region.size = bytes;
  if (to_device) {
    region.dstOffset = offset;
    vkCmdCopyBuffer(once.cmd(), staging.handle(), buffer_, 1, &region);
  } else {
    region.srcOffset = offset;
    vkCmdCopyBuffer(once.cmd(), buffer_, staging.handle(), 1, &region);
  }
  once.submit_and_wait();
  if (!to_device) staging.read({static_cast<std::byte*>(host), bytes});
}

}  // namespace semap::gpu
