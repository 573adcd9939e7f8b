#include "semantic/map_labels.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>

namespace semap::semantic {
namespace {

// Downloads P and Γ, lets `edit` change them, uploads them again: merges and recycling touch
// few labels, and the table is a few hundred kB.
void edit(LabelProbabilities& table, const std::function<void(std::vector<float>& P, std::vector<float>& gamma)>& f) {
  auto P = table.probabilities().download();
  auto gamma = table.confidence().download();
  f(P, gamma);
  table.probabilities().upload(P);
  table.confidence().upload(gamma);
}

}  // namespace

bool settled_classes_differ(std::span<const float> P, std::span<const float> gamma, std::uint32_t classes,
                            std::uint32_t a, std::uint32_t b, float min_gamma) {
  if (std::max(a, b) >= gamma.size() || std::size_t{std::max(a, b) + 1} * classes > P.size())
    throw std::out_of_range("settled_classes_differ: label " + std::to_string(std::max(a, b)) + " beyond the table");
  const auto settled = [&](std::uint32_t l) -> int {
    if (!(gamma[l] >= min_gamma)) return -1;
    const auto first = P.begin() + std::ptrdiff_t{l} * classes;
    const auto best = std::max_element(first, first + classes);
    return *best >= 0.5f ? int(best - first) : -1;
  };
  const int ca = settled(a), cb = settled(b);
  return ca >= 0 && cb >= 0 && ca != cb;
}

MapLabels::MapLabels(gpu::Context& ctx, std::uint32_t capacity, std::uint32_t classes)
    : table_(capacity), probabilities_(ctx, capacity, classes), resolve_(ctx, capacity, "label resolve") {
  upload_resolve();
}

void MapLabels::upload_resolve() {
  std::vector<std::uint32_t> resolve(table_.capacity());
  for (std::uint32_t l = 0; l < table_.capacity(); ++l) resolve[l] = table_.find(l);
  resolve_.upload(resolve);
}

void MapLabels::merged(std::span<const std::pair<std::uint32_t, std::uint32_t>> merges) {
  if (!merges.empty()) {
    const std::uint32_t n = classes();
    edit(probabilities_, [&](std::vector<float>& P, std::vector<float>& gamma) {
      for (const auto& [survivor, absorbed] : merges) merge_labels_cpu(P, gamma, n, survivor, absorbed);
    });
  }
  upload_resolve();
}

std::size_t MapLabels::recycle(std::span<const std::uint32_t> holders) {
  const auto freed = table_.recycle(holders);
  if (freed.empty()) return 0;
  const std::uint32_t n = classes();
  edit(probabilities_, [&](std::vector<float>& P, std::vector<float>& gamma) {
    for (const std::uint32_t l : freed) {  // a reused id starts as a new label
      std::fill_n(P.begin() + std::size_t{l} * n, n, 0.0f);
      gamma[l] = 0.0f;
    }
  });
  upload_resolve();
  return freed.size();
}

std::size_t MapLabels::prob_bytes() const {
  return std::size_t{table_.live()} * (classes() + 1) * sizeof(float);
}

}  // namespace semap::semantic
