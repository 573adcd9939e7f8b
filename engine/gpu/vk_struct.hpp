// Vulkan's create-info idiom without partial aggregate initialisation: every field zero but the
// structure type and the extension chain. (Written `VkX x{VK_STRUCTURE_TYPE_X}` it leaves the
// other fields to -Wmissing-field-initializers, which the project keeps on so that a push-constant
// struct missing a field is caught.)
#pragma once

#include <vulkan/vulkan.h>

namespace semap::gpu {

template <typename T>
T vk_struct(VkStructureType type, decltype(T::pNext) next = nullptr) {
  T t{};
  t.sType = type;
  t.pNext = next;
  return t;
}

}  // namespace semap::gpu
