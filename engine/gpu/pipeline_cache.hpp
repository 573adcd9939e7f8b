// The driver's pipeline cache, loaded from a file at start and written back at the end, so that
// a second start does not compile every kernel again.
#pragma once

#include "gpu/handle.hpp"

#include <filesystem>

namespace semap::gpu {

class PipelineCache {
public:
  // Starts from `file` when it holds a cache this driver accepts, else empty; an empty path
  // keeps the cache in memory only. (The programs in tools/ default to the user's cache folder.)
  PipelineCache(VkDevice device, std::filesystem::path file);

  VkPipelineCache get() const { return cache_.get(); }
  // Writes the cache to its file (nothing without one); replaces the file atomically.
  void save() const;

private:
  VkDevice device_ = VK_NULL_HANDLE;
  std::filesystem::path file_;
  Handle<VkPipelineCache> cache_;
};

}  // namespace semap::gpu
