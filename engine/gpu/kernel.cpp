#include "gpu/kernel.hpp"
#include "gpu/vk_struct.hpp"

#include "gpu/embedded_spirv.hpp"
#include "gpu/vk_check.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace semap::gpu {
namespace {

constexpr std::uint32_t kSpirvMagic = 0x07230203;
constexpr std::uint32_t kOpDecorate = 71;
constexpr std::uint32_t kOpVariable = 59;
constexpr std::uint32_t kDecorationSpecId = 1;
constexpr std::uint32_t kDecorationBinding = 33;
constexpr std::uint32_t kDecorationDescriptorSet = 34;
constexpr std::uint32_t kStorageClassPushConstant = 9;
constexpr std::uint32_t kStorageClassUniform = 2;  // a uniform block (storage buffers are class 12)
constexpr std::uint32_t kStorageClassUniformConstant = 0;  // images, samplers, texel buffers
constexpr std::uint32_t kOpTypeImage = 25;
constexpr std::uint32_t kOpTypeSampledImage = 27;
constexpr std::uint32_t kOpTypePointer = 32;
constexpr std::uint32_t kDimBuffer = 5;

}  // namespace

KernelInterface reflect(std::span<const std::uint32_t> spirv, std::string_view name) {
  if (spirv.size() < 5 || spirv[0] != kSpirvMagic)
    throw std::runtime_error("kernel '" + std::string(name) + "': not SPIR-V");
  KernelInterface out;
  std::map<std::uint32_t, std::uint32_t> binding_of;  // variable id -> binding
  std::set<std::uint32_t> bindings;
  std::set<std::uint32_t> uniform_vars;
  // Texel buffers: variables of class UniformConstant whose pointee is a sampled buffer image.
  std::set<std::uint32_t> buffer_images, sampled_buffer_images, texel_pointers, texel_vars, image_vars;
  for (std::size_t i = 5; i < spirv.size();) {
    const std::uint32_t count = spirv[i] >> 16, op = spirv[i] & 0xFFFF;
    if (count == 0 || i + count > spirv.size())
      throw std::runtime_error("kernel '" + std::string(name) + "': malformed SPIR-V");
    if (op == kOpDecorate && count >= 4) {
      const std::uint32_t decoration = spirv[i + 2], value = spirv[i + 3];
      if (decoration == kDecorationBinding) {
        bindings.insert(value);
        binding_of[spirv[i + 1]] = value;
      }
      if (decoration == kDecorationSpecId) out.spec_ids.push_back(value);
      if (decoration == kDecorationDescriptorSet && value != 0)
        throw std::runtime_error("kernel '" + std::string(name) + "': only descriptor set 0 is used");
    }
    if (op == kOpVariable && count >= 4 && spirv[i + 3] == kStorageClassPushConstant)
      out.has_push_constants = true;
    if (op == kOpVariable && count >= 4 && spirv[i + 3] == kStorageClassUniform) uniform_vars.insert(spirv[i + 2]);
    // OpTypeImage: result, sampled type, Dim, Depth, Arrayed, MS, Sampled (1: used with a sampler).
    if (op == kOpTypeImage && count >= 9 && spirv[i + 3] == kDimBuffer && spirv[i + 7] == 1)
      buffer_images.insert(spirv[i + 1]);
    if (op == kOpTypeSampledImage && count >= 3 && buffer_images.count(spirv[i + 2]))
      sampled_buffer_images.insert(spirv[i + 1]);
    if (op == kOpTypePointer && count >= 4 && spirv[i + 2] == kStorageClassUniformConstant &&
        sampled_buffer_images.count(spirv[i + 3]))
      texel_pointers.insert(spirv[i + 1]);
    if (op == kOpVariable && count >= 4 && spirv[i + 3] == kStorageClassUniformConstant) {
      if (texel_pointers.count(spirv[i + 1])) texel_vars.insert(spirv[i + 2]);
      else image_vars.insert(spirv[i + 2]);
    }
    i += count;
  }
  out.bindings = static_cast<std::uint32_t>(bindings.size());
  if (!bindings.empty() && *bindings.rbegin() != out.bindings - 1)
    throw std::runtime_error("kernel '" + std::string(name) + "': bindings must be 0..n-1");
  out.uniform.assign(out.bindings, false);
  out.texel.assign(out.bindings, false);
  for (const auto& [var, binding] : binding_of) {
    if (uniform_vars.count(var)) out.uniform[binding] = true;
    if (texel_vars.count(var)) out.texel[binding] = true;
    if (image_vars.count(var))
      throw std::runtime_error("kernel '" + std::string(name) + "': binding " + std::to_string(binding) +
                               " is an image or sampler other than a sampled texel buffer");
  }
  return out;
}

Kernel::Kernel(Context& ctx, KernelId kernel, std::uint32_t push_bytes, Workgroup workgroup,
               const SpecConstants& constants)
    : name_(kernel.name), push_bytes_(push_bytes), workgroup_(workgroup) {
  const auto words = embedded::spirv(kernel.name);
  interface_ = reflect(words, kernel.name);
  // The build scanned the source for its constants; the SPIR-V must declare no other (it may
  // declare fewer: the optimiser drops constants the code does not use).
  const auto declared = embedded::spec_ids(kernel.name);
  for (const std::uint32_t id : interface_.spec_ids)
    if (id >= 3 && std::find(declared.begin(), declared.end(), id) == declared.end())
      throw std::invalid_argument("kernel '" + name_ + "': its SPIR-V declares specialization constant " +
                                  std::to_string(id) + ", which the build's scan of its source did not find");
  if (interface_.has_push_constants != (push_bytes > 0))
    throw std::invalid_argument("kernel '" + name_ + "': shader " +
                                (interface_.has_push_constants ? "has" : "has no") +
                                " push constants but the host passes " +
                                std::to_string(push_bytes) + " bytes");
  const auto& limits = ctx.limits();
  if (push_bytes > limits.maxPushConstantsSize)
    throw std::invalid_argument("kernel '" + name_ + "': " + std::to_string(push_bytes) +
                                " bytes of push constants exceed the device's " +
                                std::to_string(limits.maxPushConstantsSize));
  if (workgroup.x > limits.maxComputeWorkGroupSize[0] || workgroup.y > limits.maxComputeWorkGroupSize[1] ||
      workgroup.z > limits.maxComputeWorkGroupSize[2] ||
      workgroup.invocations() > limits.maxComputeWorkGroupInvocations || workgroup.invocations() == 0) {
    // Built with a stream: GCC 12 warns falsely (-Wrestrict, PR105329) on the operator+ chain.
    std::ostringstream msg;
    msg << "kernel '" << name_ << "': workgroup " << workgroup.x << "x" << workgroup.y << "x" << workgroup.z
        << " exceeds the device's limits";
    throw std::invalid_argument(msg.str());
  }
  const VkDevice dev = ctx.device();

  auto mi = vk_struct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  mi.codeSize = words.size() * 4;
  mi.pCode = words.data();
  VkShaderModule module = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateShaderModule(dev, &mi, nullptr, &module));
  module_ = Handle<VkShaderModule>(dev, module, vkDestroyShaderModule);

  std::vector<VkDescriptorSetLayoutBinding> bindings(interface_.bindings);
  for (std::uint32_t b = 0; b < interface_.bindings; ++b) {
    bindings[b].binding = b;
    bindings[b].descriptorType = texel_binding(b)     ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                 : uniform_binding(b) ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                      : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    bindings[b].descriptorCount = 1;
    bindings[b].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  auto li = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
  li.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  li.bindingCount = interface_.bindings;
  li.pBindings = bindings.data();
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateDescriptorSetLayout(dev, &li, nullptr, &set_layout));
  set_layout_ = Handle<VkDescriptorSetLayout>(dev, set_layout, vkDestroyDescriptorSetLayout);

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
  auto pli = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  pli.setLayoutCount = 1;
  pli.pSetLayouts = &set_layout;
  pli.pushConstantRangeCount = push_bytes > 0 ? 1 : 0;
  pli.pPushConstantRanges = &range;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  SEMAP_VK(vkCreatePipelineLayout(dev, &pli, nullptr, &layout));
  layout_ = Handle<VkPipelineLayout>(dev, layout, vkDestroyPipelineLayout);

  // Constants 0..2: workgroup size; from 3: the kernel's own, by name. Entries the SPIR-V does
  // not declare (the workgroup triple of a kernel with a fixed size, a constant the optimiser
  // dropped) are left out: Vulkan requires map entries to name constants that exist.
  std::vector<std::uint32_t> data = {workgroup.x, workgroup.y, workgroup.z};
  std::vector<std::uint32_t> ids = {0, 1, 2};
  for (const auto& e : constants.entries()) {
    if (e.id.kernel != kernel.name)
      throw std::invalid_argument("kernel '" + name_ + "': specialization constant " + std::string(e.id.name) +
                                  " belongs to kernel '" + std::string(e.id.kernel) + "'");
    if (std::find(ids.begin(), ids.end(), e.id.id) != ids.end())
      throw std::invalid_argument("kernel '" + name_ + "': specialization constant " + std::string(e.id.name) +
                                  " is set twice");
    ids.push_back(e.id.id);
    data.push_back(e.word);
  }
  std::vector<VkSpecializationMapEntry> entries;
  for (std::uint32_t i = 0; i < ids.size(); ++i)
    if (std::find(interface_.spec_ids.begin(), interface_.spec_ids.end(), ids[i]) != interface_.spec_ids.end())
      entries.push_back({ids[i], i * 4u, 4});
  VkSpecializationInfo spec{};
  spec.mapEntryCount = static_cast<std::uint32_t>(entries.size());
  spec.pMapEntries = entries.data();
  spec.dataSize = data.size() * 4;
  spec.pData = data.data();

  auto pi = vk_struct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
  pi.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  pi.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pi.stage.module = module;
  pi.stage.pName = "main";
  pi.stage.pSpecializationInfo = &spec;
  pi.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  SEMAP_VK(vkCreateComputePipelines(dev, ctx.pipeline_cache(), 1, &pi, nullptr, &pipeline));
  pipeline_ = Handle<VkPipeline>(dev, pipeline, vkDestroyPipeline);
}

std::array<std::uint32_t, 3> Kernel::groups_for(std::uint32_t nx, std::uint32_t ny,
                                                std::uint32_t nz) const {
  return {(nx + workgroup_.x - 1) / workgroup_.x, (ny + workgroup_.y - 1) / workgroup_.y,
          (nz + workgroup_.z - 1) / workgroup_.z};
}

}  // namespace semap::gpu

namespace semap::gpu {

Workgroup linear_workgroup(const Context& ctx) {
  const std::uint32_t sub = std::max(1u, ctx.info().subgroup_size);
  return {std::max(64u, sub), 1, 1};
}

Workgroup image_workgroup(const Context& ctx) {
  const std::uint32_t sub = std::max(1u, ctx.info().subgroup_size);
  if (sub >= 64) return {16, sub / 16, 1};
  return {8, 8, 1};  // 64 invocations: a whole number of subgroups of 8, 16 or 32
}

}  // namespace semap::gpu
