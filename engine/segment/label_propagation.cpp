#include "segment/label_propagation.hpp"

#include <map>
#include <stdexcept>

namespace semap::segment {

PropagationResult propagate_labels(std::span<const std::uint32_t> segments, std::span<const std::uint32_t> area,
                                   std::span<const std::uint32_t> rendered, ImageSize size, LabelTable& table,
                                   const PropagationConfig& config, const MergeVeto& veto) {
  const std::size_t n = size.pixels();
  if (segments.size() != n || rendered.size() != n || area.size() != n)
    throw std::invalid_argument("propagate_labels: segment, area and rendered label images must have " +
                                std::to_string(n) + " pixels");
  // Overlap |s ∩ l| per (segment root, map label) and each label's visible area, with labels
  // resolved through earlier merges. Ordered maps keep the decisions independent of hashing.
  // Counted per run of equal (rendered label, segment) pixels along the rows, not per pixel:
  // the same sums with a map update per run (a frame's runs are a few thousand, its pixels 76,800).
  std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>> overlap;
  std::map<std::uint32_t, std::uint32_t> visible;
  auto count_run = [&](std::uint32_t rendered_label, std::uint32_t segment, std::uint32_t pixels) {
    if (rendered_label == LabelTable::kNone) return;
    const std::uint32_t l = table.find(rendered_label);
    if (l == LabelTable::kNone) return;
    visible[l] += pixels;
    if (segment != LabelTable::kNone) overlap[segment][l] += pixels;
  };
  for (std::size_t i = 0; i < n;) {
    std::size_t end = i + 1;
    while (end < n && rendered[end] == rendered[i] && segments[end] == segments[i]) ++end;
    count_run(rendered[i], segments[i], static_cast<std::uint32_t>(end - i));
    i = end;
  }

  PropagationResult out;
  std::map<std::uint32_t, std::uint32_t> assigned;  // segment root -> map label
  // Segments in increasing root order (raster order of their first pixel).
  std::map<std::uint32_t, std::uint32_t> roots;
  for (std::size_t i = 0; i < n; ++i)
    if (segments[i] != LabelTable::kNone && segments[i] == i) roots.emplace(segments[i], area[i]);
  for (const auto& [root, pixels] : roots) {
    if (pixels < config.min_segment_area) {
      ++out.small;
      continue;
    }
    std::uint32_t best = LabelTable::kNone, best_overlap = 0;
    std::vector<std::uint32_t> to_merge;
    if (const auto it = overlap.find(root); it != overlap.end()) {
      for (const auto& [l, o] : it->second) {
        const std::uint32_t live = table.find(l);  // may have been merged earlier this frame
        if (o > best_overlap) best = live, best_overlap = o;
        if (o >= config.min_merge_pixels && o >= config.merge_ratio * visible[l]) to_merge.push_back(live);
      }
    }
    const bool propagate = best != LabelTable::kNone &&
                           (best_overlap >= config.propagate_ratio * pixels ||
                            best_overlap >= config.propagate_ratio * visible[best]);
    std::uint32_t label = LabelTable::kNone;
    if (propagate) {
      label = best;
      ++out.propagated;
      for (const std::uint32_t other : to_merge) {
        const std::uint32_t a = table.find(label), b = table.find(other);
        if (a == b) continue;
        if (veto && veto(a, b)) {
          ++out.vetoed;
          continue;
        }
        label = table.merge(a, b);
        out.merges.emplace_back(label, a == label ? b : a);
      }
    } else {
      label = table.create();
      if (label == LabelTable::kNone) ++out.refused;
      else ++out.created;
    }
    assigned.emplace(root, label);
  }

  // Each segment's final label once (after every merge of this frame), then per pixel.
  for (auto& [root, label] : assigned)
    if (label != LabelTable::kNone) label = table.find(label);
  out.pixel_labels.assign(n, LabelTable::kNone);
  std::uint32_t last_segment = LabelTable::kNone, last_label = LabelTable::kNone;
  for (std::size_t i = 0; i < n; ++i) {
    if (segments[i] == LabelTable::kNone) continue;
    if (segments[i] != last_segment) {
      const auto it = assigned.find(segments[i]);
      last_segment = segments[i];
      last_label = it != assigned.end() ? it->second : LabelTable::kNone;
    }
    out.pixel_labels[i] = last_label;
  }
  return out;
}

}  // namespace semap::segment
