// The semantic evaluation protocol of DESIGN.md run alongside the pipeline: right after a frame
// with ground-truth labels has been processed, the map's class per pixel is rendered at that
// frame's (estimated) pose and compared with the labels (semantic::SemanticMetrics ignores
// ground truth 0 and counts pixels without a prediction as wrong). Shared by `semap run`,
// `semap eval` and benchmarks/pipeline/semantic_modes.
#pragma once

#include "pipeline/pipeline.hpp"
#include "semantic/semantic_metrics.hpp"

#include <string>

namespace semap::pipeline {

class SemanticEvaluation {
public:
  // every: evaluate frames whose index + 1 is a multiple of it (1: every labelled frame; 0: none).
  explicit SemanticEvaluation(std::size_t every = 1, std::uint32_t classes = class_count);

  // Call right after pipeline.process(frame) returned `report`. Returns whether the frame was evaluated.
  bool add(Pipeline& pipeline, const io::Frame& frame, const FrameReport& report);

  bool empty() const { return metrics_.summary().frames == 0; }
  semantic::SemanticSummary summary() const { return metrics_.summary(); }
  const semantic::SemanticMetrics& metrics() const { return metrics_; }
  std::size_t every() const { return every_; }

private:
  std::size_t every_;
  semantic::SemanticMetrics metrics_;
};

// The figures as a text table: per class accuracy and IoU (classes present in the ground
// truth), then class average, pixel average, mean IoU and coverage, in percent.
std::string semantic_table(const semantic::SemanticSummary& summary);

}  // namespace semap::pipeline
