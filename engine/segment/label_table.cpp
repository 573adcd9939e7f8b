#include "segment/label_table.hpp"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>

namespace semap::segment {

LabelTable::LabelTable(std::uint32_t capacity)
    : capacity_(capacity), parent_(capacity, kNone), used_(capacity, false) {
  if (capacity == 0) throw std::invalid_argument("label table: capacity 0");
  free_.reserve(capacity);
  for (std::uint32_t l = capacity; l-- > 0;) free_.push_back(l);
}

std::uint32_t LabelTable::create() {
  if (free_.empty()) {
    ++refused_;
    return kNone;
  }
  const std::uint32_t l = free_.back();
  free_.pop_back();
  used_[l] = true;
  parent_[l] = l;
  ++live_;
  high_water_ = std::max(high_water_, l + 1);
  return l;
}

std::uint32_t LabelTable::find(std::uint32_t l) {
  if (l >= capacity_ || !used_[l]) return kNone;
  while (parent_[l] != l) l = parent_[l] = parent_[parent_[l]];  // path halving
  return l;
}

std::uint32_t LabelTable::merge(std::uint32_t a, std::uint32_t b) {
  a = find(a);
  b = find(b);
  if (a == kNone || b == kNone)
    throw std::invalid_argument("label table: merge of a label not in use (" + std::to_string(a) + ", " +
                                std::to_string(b) + ")");
  if (a == b) return a;
  if (b < a) std::swap(a, b);
  parent_[b] = a;
  return a;
}

std::vector<std::uint32_t> LabelTable::recycle(std::span<const std::uint32_t> holders) {
  // A label survives if it holds surfels or some label in use resolves through it.
  std::vector<bool> needed(capacity_, false);
  for (std::uint32_t l = 0; l < capacity_; ++l) {
    if (!used_[l] || l >= holders.size() || holders[l] == 0) continue;
    for (std::uint32_t a = l;; a = parent_[a]) {
      if (needed[a]) break;
      needed[a] = true;
      if (parent_[a] == a) break;
    }
  }
  std::vector<std::uint32_t> freed;
  for (std::uint32_t l = capacity_; l-- > 0;)
    if (used_[l] && !needed[l]) {
      used_[l] = false;
      parent_[l] = kNone;
      free_.push_back(l);
      freed.push_back(l);
      --live_;
    }
  // Keep the smallest free id on top so ids stay compact.
  std::sort(free_.begin(), free_.end(), std::greater<>());
  return freed;
}

}  // namespace semap::segment
