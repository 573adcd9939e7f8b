#include "segment/label_propagation.hpp"

#include <map>
#include <set>
#include <stdexcept>

namespace semap::segment {
namespace {

// The class the network names on at least `share` of a segment's pixels (0, unknown, never
// counts as one), or -1.
int named_class(const std::vector<std::uint32_t>& pixels_per_class, std::uint32_t pixels, float share) {
  for (std::size_t c = 1; c < pixels_per_class.size(); ++c)
    if (pixels_per_class[c] > 0 && float(pixels_per_class[c]) >= share * float(pixels)) return int(c);
  return -1;
}

}  // namespace

PropagationResult propagate_labels(std::span<const std::uint32_t> segments, std::span<const std::uint32_t> area,
                                   std::span<const std::uint32_t> rendered, ImageSize size, LabelTable& table,
                                   const PropagationConfig& config, const MergeVeto& veto, LabelSplit* split) {
  const std::size_t n = size.pixels();
  if (segments.size() != n || rendered.size() != n || area.size() != n)
    throw std::invalid_argument("propagate_labels: segment, area and rendered label images must have " +
                                std::to_string(n) + " pixels");
  // Overlap |s ∩ l| per (segment root, map label) and each label's visible area, with labels
  // resolved through earlier merges. Ordered maps keep the decisions independent of hashing.
  std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>> overlap;
  std::map<std::uint32_t, std::uint32_t> visible;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t l = rendered[i] == LabelTable::kNone ? LabelTable::kNone : table.find(rendered[i]);
    if (l == LabelTable::kNone) continue;
    ++visible[l];
    if (segments[i] != LabelTable::kNone) ++overlap[segments[i]][l];
  }
  // The split rule's evidence: pixels per network class in each segment.
  const bool splitting = split && split->config.frames > 0;
  std::map<std::uint32_t, std::vector<std::uint32_t>> named;
  if (splitting) {
    if (split->network.size() != n || !split->settled_class)
      throw std::invalid_argument("propagate_labels: the split rule needs the network's class at each of the " +
                                  std::to_string(n) + " pixels and the labels' settled classes");
    for (std::size_t i = 0; i < n; ++i) {
      if (segments[i] == LabelTable::kNone) continue;
      auto& counts = named[segments[i]];
      if (counts.size() <= split->network[i]) counts.resize(std::size_t{split->network[i]} + 1, 0);
      ++counts[split->network[i]];
    }
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> history;  // this frame's, for the next
  std::set<std::uint32_t> replaced;  // roots of the segments split off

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
    std::uint32_t best = LabelTable::kNone, best_overlap = 0, best_visible = 0;
    std::vector<std::uint32_t> to_merge;
    if (const auto it = overlap.find(root); it != overlap.end()) {
      for (const auto& [l, o] : it->second) {
        const std::uint32_t live = table.find(l);  // may have been merged earlier this frame
        if (o > best_overlap) best = live, best_overlap = o, best_visible = visible[l];
        if (o >= config.min_merge_pixels && o >= config.merge_ratio * visible[l]) to_merge.push_back(live);
      }
    }
    const bool propagate = best != LabelTable::kNone &&
                           (best_overlap >= config.propagate_ratio * pixels ||
                            best_overlap >= config.propagate_ratio * visible[best]);
    std::uint32_t label = LabelTable::kNone;
    if (propagate && splitting && float(best_overlap) < split->config.part * float(best_visible)) {
      const int held = split->settled_class(best);
      const int seen = named_class(named[root], pixels, split->config.share);
      if (held >= 0 && seen >= 0 && seen != held) {
        const std::pair<std::uint32_t, std::uint32_t> key{best, std::uint32_t(seen)};
        const auto before = split->history.find(key);
        const std::uint32_t frames = (before == split->history.end() ? 0 : before->second) + 1;
        if (frames < split->config.frames) {
          history[key] = frames;
        } else if ((label = table.create()) != LabelTable::kNone) {  // full: it keeps the label below
          ++out.split, ++out.created;
          replaced.insert(root);
        }
      }
    }
    if (label != LabelTable::kNone) {
      // split off
    } else if (propagate) {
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

  if (splitting) split->history = std::move(history);

  out.pixel_labels.assign(n, LabelTable::kNone);
  out.replace.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (segments[i] == LabelTable::kNone) continue;
    const auto it = assigned.find(segments[i]);
    if (it != assigned.end() && it->second != LabelTable::kNone) out.pixel_labels[i] = table.find(it->second);
    if (!replaced.empty() && replaced.count(segments[i])) out.replace[i] = 1;
  }
  return out;
}

}  // namespace semap::segment
