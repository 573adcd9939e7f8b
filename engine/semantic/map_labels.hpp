// The map's segment labels and what each knows (DESIGN.md "Segments and labels", paper eqs.
// 5–8): the host's label table (ids, merges by union-find, recycling), each label's class
// distribution P and confidence Γ on the device, and the resolve table the kernels read (each
// label -> the label it now stands for). Every change of that state goes through here: merged
// labels combine P and Γ Γ-weighted, a recycled id starts again from P = 0, Γ = 0, and the
// resolve table follows both.
#pragma once

#include "gpu/buffer.hpp"
#include "segment/label_table.hpp"
#include "semantic/block_fusion.hpp"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace semap::semantic {

// Whether labels a and b (P: labels × classes, gamma: labels) each hold a settled class and the
// two differ: both Γ ≥ min_gamma, each label's most likely class at least 0.5, and those classes
// not the same. Two such labels are two surfaces the network tells apart (a sofa on the floor);
// label propagation sees one segment across them only where the edge map has a gap at their
// contact edge, and uniting them would give both one class.
bool settled_classes_differ(std::span<const float> P, std::span<const float> gamma, std::uint32_t classes,
                            std::uint32_t a, std::uint32_t b, float min_gamma);

class MapLabels {
public:
  MapLabels(gpu::Context& ctx, std::uint32_t capacity, std::uint32_t classes);

  segment::LabelTable& table() { return table_; }
  const segment::LabelTable& table() const { return table_; }
  LabelProbabilities& probabilities() { return probabilities_; }
  const gpu::TypedBuffer<std::uint32_t>& resolve() const { return resolve_; }
  std::uint32_t capacity() const { return table_.capacity(); }
  std::uint32_t classes() const { return probabilities_.classes(); }

  // The table merged these labels (label propagation): P and Γ follow, and the resolve table.
  // Merges are rare (a few per frame at most), so they are applied on a host copy of P and Γ.
  void merged(std::span<const std::pair<std::uint32_t, std::uint32_t>> survivor_absorbed);
  // Frees every label no surfel holds (holders[l]: surfels holding l) and that nothing resolves
  // to; returns how many were freed.
  std::size_t recycle(std::span<const std::uint32_t> holders);
  // Uploads the resolve table after the table changed (new merges).
  void upload_resolve();

  // Bytes held for class probabilities: labels in use × (N + 1) floats (P and Γ).
  std::size_t prob_bytes() const;

private:
  segment::LabelTable table_;
  LabelProbabilities probabilities_;
  gpu::TypedBuffer<std::uint32_t> resolve_;
};

}  // namespace semap::semantic
