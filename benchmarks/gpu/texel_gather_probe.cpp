// A probe of the device, not of semap: the same gathered vec4 loads through a storage buffer and
// through a uniform texel buffer (RGBA32F view of the same memory), interleaved in one process so
// that the machine's load hits both alike, with the outputs compared. On llvmpipe a storage-buffer
// load at a per-lane address is a loop over the SIMD lanes with a branch per lane, while a texel
// fetch gathers; every per-pixel kernel of semap reads storage buffers today (benchmarks/RESULTS.md,
// issue 13). Raw Vulkan on purpose: engine/gpu binds storage and uniform buffers only.
//
//   build/benchmarks/gpu/texel_gather_probe [--sequential]
#include <vulkan/vulkan.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw std::runtime_error(std::string(what) + " failed: VkResult " + std::to_string(r));
}

struct HostBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* data = nullptr;
};

HostBuffer make_buffer(VkDevice dev, const VkPhysicalDeviceMemoryProperties& mp, VkDeviceSize bytes,
                       VkBufferUsageFlags use) {
  HostBuffer b;
  VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bci.size = bytes;
  bci.usage = use;
  check(vkCreateBuffer(dev, &bci, nullptr, &b.buffer), "vkCreateBuffer");
  VkMemoryRequirements mr;
  vkGetBufferMemoryRequirements(dev, b.buffer, &mr);
  std::uint32_t type = 0;
  const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  while (type < mp.memoryTypeCount && !((mr.memoryTypeBits >> type & 1u) && (mp.memoryTypes[type].propertyFlags & want) == want))
    ++type;
  if (type == mp.memoryTypeCount) throw std::runtime_error("no host-visible coherent memory");
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = mr.size;
  mai.memoryTypeIndex = type;
  check(vkAllocateMemory(dev, &mai, nullptr, &b.memory), "vkAllocateMemory");
  check(vkBindBufferMemory(dev, b.buffer, b.memory, 0), "vkBindBufferMemory");
  check(vkMapMemory(dev, b.memory, 0, bytes, 0, &b.data), "vkMapMemory");
  return b;
}

int run(bool sequential) {
  VkApplicationInfo ai{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  ai.apiVersion = VK_API_VERSION_1_2;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &ai;
  VkInstance inst;
  check(vkCreateInstance(&ici, nullptr, &inst), "vkCreateInstance");
  std::uint32_t count = 0;
  vkEnumeratePhysicalDevices(inst, &count, nullptr);
  if (count == 0) throw std::runtime_error("no Vulkan device");
  std::vector<VkPhysicalDevice> pds(count);
  vkEnumeratePhysicalDevices(inst, &count, pds.data());
  const VkPhysicalDevice pd = pds[0];
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(pd, &props);
  const std::uint32_t n = 320 * 240 * 4;  // a 4x index map's pixels
  std::printf("device: %s (maxTexelBufferElements %u)\n", props.deviceName, props.limits.maxTexelBufferElements);
  if (props.limits.maxTexelBufferElements < n) throw std::runtime_error("the device's texel buffers are too small");

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = 0;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  VkDevice dev;
  check(vkCreateDevice(pd, &dci, nullptr, &dev), "vkCreateDevice");
  VkQueue queue;
  vkGetDeviceQueue(dev, 0, 0, &queue);
  VkPhysicalDeviceMemoryProperties mp;
  vkGetPhysicalDeviceMemoryProperties(pd, &mp);

  const HostBuffer src = make_buffer(dev, mp, n * 16ull, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
  const HostBuffer idx = make_buffer(dev, mp, n * 4ull, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  const HostBuffer dst = make_buffer(dev, mp, n * 16ull, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
  std::mt19937 rng(1);
  auto* values = static_cast<float*>(src.data);
  for (std::uint32_t i = 0; i < n * 4; ++i) values[i] = float(rng() % 1000);
  auto* index = static_cast<std::uint32_t*>(idx.data);
  for (std::uint32_t i = 0; i < n; ++i) index[i] = sequential ? i : rng() % n;

  VkBufferViewCreateInfo vci{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  vci.buffer = src.buffer;
  vci.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  vci.range = VK_WHOLE_SIZE;
  VkBufferView view;
  check(vkCreateBufferView(dev, &vci, nullptr, &view), "vkCreateBufferView");

  VkDescriptorSetLayoutBinding lb[4]{};
  for (std::uint32_t i = 0; i < 4; ++i) {
    lb[i].binding = i;
    lb[i].descriptorCount = 1;
    lb[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    lb[i].descriptorType = i == 3 ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  }
  VkDescriptorSetLayoutCreateInfo lci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  lci.bindingCount = 4;
  lci.pBindings = lb;
  VkDescriptorSetLayout dsl;
  check(vkCreateDescriptorSetLayout(dev, &lci, nullptr, &dsl), "vkCreateDescriptorSetLayout");
  const VkPushConstantRange pcr{VK_SHADER_STAGE_COMPUTE_BIT, 0, 8};
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  plci.setLayoutCount = 1;
  plci.pSetLayouts = &dsl;
  plci.pushConstantRangeCount = 1;
  plci.pPushConstantRanges = &pcr;
  VkPipelineLayout layout;
  check(vkCreatePipelineLayout(dev, &plci, nullptr, &layout), "vkCreatePipelineLayout");
  std::ifstream file(SEMAP_TEXEL_PROBE_SPV, std::ios::binary);
  const std::vector<char> code((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (code.empty() || code.size() % 4 != 0) throw std::runtime_error("cannot read " SEMAP_TEXEL_PROBE_SPV);
  std::vector<std::uint32_t> words(code.size() / 4);
  std::memcpy(words.data(), code.data(), code.size());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  smci.codeSize = code.size();
  smci.pCode = words.data();
  VkShaderModule module;
  check(vkCreateShaderModule(dev, &smci, nullptr, &module), "vkCreateShaderModule");
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module, "main", nullptr};
  cpci.layout = layout;
  VkPipeline pipeline;
  check(vkCreateComputePipelines(dev, VK_NULL_HANDLE, 1, &cpci, nullptr, &pipeline), "vkCreateComputePipelines");

  const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3}, {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1}};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpci.maxSets = 1;
  dpci.poolSizeCount = 2;
  dpci.pPoolSizes = sizes;
  VkDescriptorPool pool;
  check(vkCreateDescriptorPool(dev, &dpci, nullptr, &pool), "vkCreateDescriptorPool");
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  dsai.descriptorPool = pool;
  dsai.descriptorSetCount = 1;
  dsai.pSetLayouts = &dsl;
  VkDescriptorSet set;
  check(vkAllocateDescriptorSets(dev, &dsai, &set), "vkAllocateDescriptorSets");
  const VkDescriptorBufferInfo infos[3] = {{src.buffer, 0, VK_WHOLE_SIZE}, {idx.buffer, 0, VK_WHOLE_SIZE}, {dst.buffer, 0, VK_WHOLE_SIZE}};
  VkWriteDescriptorSet writes[4]{};
  for (std::uint32_t i = 0; i < 4; ++i) {
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = lb[i].descriptorType;
    if (i < 3) writes[i].pBufferInfo = &infos[i];
    else writes[i].pTexelBufferView = &view;
  }
  vkUpdateDescriptorSets(dev, 4, writes, 0, nullptr);

  VkCommandPoolCreateInfo cpi{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  cpi.queueFamilyIndex = 0;
  VkCommandPool cmd_pool;
  check(vkCreateCommandPool(dev, &cpi, nullptr, &cmd_pool), "vkCreateCommandPool");
  VkCommandBufferAllocateInfo cbai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cbai.commandPool = cmd_pool;
  cbai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cbai.commandBufferCount = 1;
  VkCommandBuffer cmd;
  check(vkAllocateCommandBuffers(dev, &cbai, &cmd), "vkAllocateCommandBuffers");

  std::vector<double> ms[2];
  std::vector<float> out[2];
  for (int rep = 0; rep < 22; ++rep)
    for (std::uint32_t mode = 0; mode < 2; ++mode) {
      VkCommandBufferBeginInfo bbi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      check(vkBeginCommandBuffer(cmd, &bbi), "vkBeginCommandBuffer");
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
      const std::uint32_t push[2] = {n, mode};
      vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, 8, push);
      vkCmdDispatch(cmd, (n + 63) / 64, 1, 1);
      check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
      VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
      si.commandBufferCount = 1;
      si.pCommandBuffers = &cmd;
      const auto t0 = std::chrono::steady_clock::now();
      check(vkQueueSubmit(queue, 1, &si, VK_NULL_HANDLE), "vkQueueSubmit");
      check(vkQueueWaitIdle(queue), "vkQueueWaitIdle");
      if (rep >= 2) ms[mode].push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (rep == 0) out[mode].assign(static_cast<float*>(dst.data), static_cast<float*>(dst.data) + n * 4);
    }
  for (std::uint32_t mode = 0; mode < 2; ++mode) {
    std::sort(ms[mode].begin(), ms[mode].end());
    std::printf("%-15s median %7.2f ms, min %7.2f ms (%u invocations x 8 %s vec4 loads, %zu runs)\n",
                mode ? "texel buffer" : "storage buffer", ms[mode][ms[mode].size() / 2], ms[mode][0], n,
                sequential ? "neighbouring" : "random", ms[mode].size());
  }
  std::printf("storage / texel: %.2f; outputs %s\n", ms[0][ms[0].size() / 2] / ms[1][ms[1].size() / 2],
              out[0] == out[1] ? "identical" : "DIFFER");
  return out[0] == out[1] ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc > 1 && std::string(argv[1]) == "--sequential");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "texel_gather_probe: %s\n", e.what());
    return 1;
  }
}
