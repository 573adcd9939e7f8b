// The semantic evaluation protocol of DESIGN.md run alongside the pipeline: right after a frame
// with ground-truth labels has been processed, the map's class per pixel is rendered at that
// frame's (estimated) pose and compared with the labels (semantic::SemanticMetrics ignores
// ground truth 0 and counts pixels without a prediction as wrong). Where the map has no surface
// the view shows that frame's network class, marked (semantic/class_view.hpp), so every mode is
// scored on the same pixels, all with ground truth; the pixels the map itself labels are scored
// again on their own (covered_summary), and coverage is their share. Shared by `semap run`,
// `semap eval` and benchmarks/pipeline/semantic_modes.
#pragma once

#include "pipeline/pipeline.hpp"
#include "semantic/semantic_metrics.hpp"

#include <optional>
#include <string>

namespace semap::pipeline {

class SemanticEvaluation {
public:
  // every: evaluate frames whose index + 1 is a multiple of it (1: every labelled frame; 0: none).
  // until: only frames with a smaller index (0: no limit), for a run that goes on past its
  // evaluated frames (a memory figure further on).
  explicit SemanticEvaluation(std::size_t every = 1, std::uint32_t classes = class_count, std::size_t until = 0);

  // Call right after pipeline.process(frame) returned `report`. Returns whether the frame was evaluated.
  bool add(Pipeline& pipeline, const io::Frame& frame, const FrameReport& report);
  // Whether `frame` is one to evaluate, and scoring a view of it (for semantic stages a program
  // drives beside a Pipeline).
  bool wants(const io::Frame& frame) const;
  void add(const semantic::ClassView& view, const io::Frame& frame);

  bool empty() const { return metrics_.summary().frames == 0; }
  // All labelled pixels; coverage: the fraction of them the map labelled.
  semantic::SemanticSummary summary() const { return with_coverage(metrics_.summary(), covered_.summary()); }
  // Only the pixels the map labelled (coverage 1).
  semantic::SemanticSummary covered_summary() const { return covered_.summary(); }
  const semantic::SemanticMetrics& metrics() const { return metrics_; }
  const semantic::SemanticMetrics& covered_metrics() const { return covered_; }
  // The summary of `all` with the coverage of `covered` (pixel counts of the same frames).
  static semantic::SemanticSummary with_coverage(semantic::SemanticSummary all, const semantic::SemanticSummary& covered);
  std::size_t every() const { return every_; }

private:
  std::size_t every_, until_;
  semantic::SemanticMetrics metrics_, covered_;
};

// The figures as a text table: per class accuracy and IoU (classes present in the ground
// truth), then class average, pixel average, mean IoU and coverage, in percent.
// With `covered`: a second column on the pixels the map labelled.
std::string semantic_table(const semantic::SemanticSummary& summary,
                           const std::optional<semantic::SemanticSummary>& covered = std::nullopt);

}  // namespace semap::pipeline
