#include "gpu/pipeline_cache.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/vk_check.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace semap::gpu {

PipelineCache::PipelineCache(VkDevice device, std::filesystem::path file)
    : device_(device), file_(std::move(file)) {
  std::vector<char> data;
  if (!file_.empty()) {
    std::ifstream in(file_, std::ios::binary);
    if (in) data.assign(std::istreambuf_iterator<char>(in), {});
    // The driver checks the header (vendor, device, cache UUID) and ignores a foreign cache;
    // a short or truncated file is dropped here rather than handed over.
    if (data.size() < 32) data.clear();
  }
  auto info = vk_struct<VkPipelineCacheCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO);
  info.initialDataSize = data.size();
  info.pInitialData = data.empty() ? nullptr : data.data();
  VkPipelineCache cache = VK_NULL_HANDLE;
  if (vkCreatePipelineCache(device_, &info, nullptr, &cache) != VK_SUCCESS) {
    info.initialDataSize = 0;
    info.pInitialData = nullptr;
    SEMAP_VK(vkCreatePipelineCache(device_, &info, nullptr, &cache));
  }
  cache_ = Handle<VkPipelineCache>(device_, cache, vkDestroyPipelineCache);
}

void PipelineCache::save() const {
  if (file_.empty() || !cache_) return;
  std::size_t size = 0;
  SEMAP_VK(vkGetPipelineCacheData(device_, cache_.get(), &size, nullptr));
  std::vector<char> data(size);
  SEMAP_VK(vkGetPipelineCacheData(device_, cache_.get(), &size, data.data()));
  std::filesystem::create_directories(file_.parent_path());
  const auto tmp = file_.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(data.data(), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error("cannot write pipeline cache " + tmp);
  }
  std::filesystem::rename(tmp, file_);  // atomic: readers never see half a file
}

}  // namespace semap::gpu
