// The map's segment labels on the host (DESIGN.md "Segments and labels"): a fixed capacity,
// union-find for merges (a merged label resolves to its survivor), and recycling of labels that
// no surfel holds any more. The class probabilities of each label live on the device
// (semantic::LabelProbabilities); this table only does the bookkeeping.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace semap::segment {

class LabelTable {
public:
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;

  explicit LabelTable(std::uint32_t capacity);

  std::uint32_t capacity() const { return capacity_; }
  std::uint32_t live() const { return live_; }          // labels in use (roots and merged ones)
  std::uint64_t refused() const { return refused_; }    // new labels refused because the table was full
  std::uint32_t high_water() const { return high_water_; }  // 1 + the largest id ever handed out

  // A fresh label, or kNone (counted in refused()) when the table is full.
  std::uint32_t create();
  // The label `l` now stands for (itself unless merged).
  std::uint32_t find(std::uint32_t l);
  // Merges b into a (or a into b: the smaller id survives); returns the survivor.
  std::uint32_t merge(std::uint32_t a, std::uint32_t b);
  bool in_use(std::uint32_t l) const { return l < capacity_ && used_[l]; }
  // Frees every label that holds no surfel and that no other label resolves to. holders[l]:
  // surfels holding label l. Returns the freed labels, for resetting their probabilities.
  std::vector<std::uint32_t> recycle(std::span<const std::uint32_t> holders);

private:
  std::uint32_t capacity_;
  std::vector<std::uint32_t> parent_;
  std::vector<bool> used_;
  std::vector<std::uint32_t> free_;  // a stack of free ids, smallest on top
  std::uint32_t live_ = 0;
  std::uint32_t high_water_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace semap::segment
