#include "gpu/embedded_spirv.hpp"

#include <stdexcept>
#include <string>

namespace semap::gpu::embedded {

namespace {

const EmbeddedKernel& find(std::string_view name) {
  for (const auto& k : all_kernels())
    if (k.name == name) return k;
  std::string known;
  const auto stage = name.substr(0, name.find('/'));
  for (const auto& k : all_kernels())
    if (k.name.substr(0, k.name.find('/')) == stage) known += " " + std::string(k.name);
  throw std::invalid_argument("no embedded kernel '" + std::string(name) + "'" +
                              (known.empty() ? std::string() : "; kernels of that stage:" + known));
}

}  // namespace

std::span<const std::uint32_t> spirv(std::string_view name) {
  const auto& k = find(name);
  return {k.words, k.word_count};
}

std::span<const std::uint32_t> spec_ids(std::string_view name) { return find(name).spec_ids; }

}  // namespace semap::gpu::embedded
