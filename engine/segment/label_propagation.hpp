// Incremental label propagation and merging (Tateno et al. 2015; DESIGN.md "Segments and
// labels"): each frame segment is compared with the map labels rendered at the current pose.
// It takes the label it overlaps most when the overlap is large enough (propagation), unites
// map labels it covers substantially (merging), or gets a new label. The result is a per-pixel
// frame label image that surfel fusion writes into the surfels it touches.
#pragma once

#include "segment/label_table.hpp"
#include "base/image_size.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <vector>

namespace semap::segment {

struct PropagationConfig {
  std::uint32_t min_segment_area = 30;  // pixels; smaller segments leave surfel labels alone
  float propagate_ratio = 0.2f;  // overlap / segment area (or / visible label area) to take a label
  float merge_ratio = 0.5f;      // overlap / visible label area for each of the labels to unite
  std::uint32_t min_merge_pixels = 40;  // and at least this many overlapping pixels each
};

struct PropagationResult {
  std::vector<std::uint32_t> pixel_labels;  // per pixel: the segment's map label, or LabelTable::kNone
  std::vector<std::pair<std::uint32_t, std::uint32_t>> merges;  // (survivor, absorbed), in order
  std::uint32_t propagated = 0, created = 0, refused = 0, small = 0;
  std::uint32_t vetoed = 0;  // merges the veto refused
};

// Asked before two live labels unite: true refuses the merge (the segment then takes the label
// it overlaps most, as without the other). Empty: every merge the overlaps call for happens.
using MergeVeto = std::function<bool(std::uint32_t a, std::uint32_t b)>;

// segments: per-pixel component root (kNoLabel on edges); area: per-root pixel counts (as
// segment::Components writes them); rendered: the map's surfel labels rendered at the pose
// (LabelTable::kNone where no surfel). The table is updated (new labels, merges).
PropagationResult propagate_labels(std::span<const std::uint32_t> segments, std::span<const std::uint32_t> area,
                                   std::span<const std::uint32_t> rendered, ImageSize size, LabelTable& table,
                                   const PropagationConfig& config = {}, const MergeVeto& veto = {});

}  // namespace semap::segment
