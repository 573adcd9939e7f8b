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
#include <map>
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

// Splitting a segment off the label it would take, when the network keeps naming another class
// on it than the label holds. Propagation alone cannot undo a wrong label: a painting whose
// surfels once took the wall's label (first seen too small to be a segment of its own, or on a
// frame whose semantic edges missed it) is then, frame after frame, a segment that overlaps
// only the wall's label and takes it, however clearly the network calls it a painting; the
// label fuses the wall's evidence, so the painting is wall for good. A split asks for the
// network's class on the segment, not on one frame's cells: the segment must be a part of the
// label's view (a whole object the network misnames in one view is what the fusion averages
// away), the network must name one other class on at least `share` of its pixels, and it must
// do so for `frames` frames in a row.
struct SplitConfig {
  std::uint32_t frames = 0;  // 0: never split (Tateno et al.'s propagation)
  float share = 0.5f;        // of the segment's pixels on which the network names the other class
  float part = 0.5f;         // overlap / the label's visible area below which the segment is a part
};

// What the split rule reads each frame, and what it remembers between frames.
struct LabelSplit {
  SplitConfig config;
  std::span<const std::uint8_t> network;  // this frame's network class per pixel (0: unknown)
  std::function<int(std::uint32_t label)> settled_class;  // the label's settled class, -1 if none
  // (label, class) → frames in a row on which a part of the label was seen as that class.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> history;
};

struct PropagationResult {
  std::vector<std::uint32_t> pixel_labels;  // per pixel: the segment's map label, or LabelTable::kNone
  // Per pixel: 1 where its segment split off (LabelSplit); its surfels take the new label at once
  // (common/label.glsl SEMAP_LABEL_REPLACE) instead of after the confidence rule's count-down.
  std::vector<std::uint8_t> replace;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> merges;  // (survivor, absorbed), in order
  std::uint32_t propagated = 0, created = 0, refused = 0, small = 0;
  std::uint32_t vetoed = 0;  // merges the veto refused
  std::uint32_t split = 0;   // segments split off their label (LabelSplit)
};

// Asked before two live labels unite: true refuses the merge (the segment then takes the label
// it overlaps most, as without the other). Empty: every merge the overlaps call for happens.
using MergeVeto = std::function<bool(std::uint32_t a, std::uint32_t b)>;

// segments: per-pixel component root (kNoLabel on edges); area: per-root pixel counts (as
// segment::Components writes them); rendered: the map's surfel labels rendered at the pose
// (LabelTable::kNone where no surfel). The table is updated (new labels, merges). split: null, or
// config.frames 0, for no splits; its history is updated.
PropagationResult propagate_labels(std::span<const std::uint32_t> segments, std::span<const std::uint32_t> area,
                                   std::span<const std::uint32_t> rendered, ImageSize size, LabelTable& table,
                                   const PropagationConfig& config = {}, const MergeVeto& veto = {},
                                   LabelSplit* split = nullptr);

}  // namespace semap::segment
