// The semantic half of the per-frame flow (DESIGN.md, paper Fig. 2): after SLAM has fused frame
// t at pose T_t and the CNN has produced S̃ for it,
//   B^g from the frame's vertex/normal maps; B = B^g ∨ B^s (semantic edges of S̃'s argmax);
//   connected components -> frame segments; the map's labels rendered at T_t -> propagation
//   and merging on the host -> surfels take their segment's label (map update);
//   the labels rendered again -> L -> per-8×8-block probability fusion into each label's (P, Γ).
// Modes (the paper's comparisons, one engine): segment (the method), geometric (B = B^g only,
// "Ours-Geometric-Only"), surfel (SemanticFusion-style per-surfel Bayesian fusion on the same
// map and CNN), frame (the CNN alone, no map).
#pragma once

#include "cnn/layers.hpp"
#include "gpu/command_stream.hpp"
#include "gpu/stage_statistics.hpp"
#include "gpu/timeline.hpp"
#include "segment/components.hpp"
#include "segment/geometric_edges.hpp"
#include "segment/label_propagation.hpp"
#include "segment/label_table.hpp"
#include "segment/label_write.hpp"
#include "segment/semantic_edges.hpp"
#include "semantic/segment_fusion.hpp"
#include "semantic/semantic_render.hpp"
#include "semantic/surfel_fusion.hpp"
#include "slam/preprocess.hpp"
#include "slam/surfel_map.hpp"

#include <functional>
#include <optional>
#include <string_view>

namespace semap::pipeline {

enum class SemanticMode { segment, geometric, surfel, frame };
SemanticMode parse_mode(std::string_view name);  // throws naming the valid modes
const char* mode_name(SemanticMode mode);

struct SemanticConfig {
  SemanticMode mode = SemanticMode::segment;
  std::uint32_t label_capacity = 16384;
  std::uint32_t classes = 14;
  std::uint32_t cell = 8;  // CNN output stride
  segment::GeometricEdgeConfig edges{};
  segment::PropagationConfig propagation{};
  std::uint32_t max_label_confidence = 10;
  std::uint32_t recycle_interval = 30;  // frames between label recycling passes (0: never)
  std::size_t warmup_frames = 0;        // left out of the stage medians (Pipeline uses SLAM's)
  float render_footprint_px = 1.5f;     // splat radius cap of the label rendering
};

struct SemanticCounts {
  std::uint32_t labels = 0;          // labels in use
  std::uint64_t labels_refused = 0;  // new labels refused: the table was full
  std::uint64_t merges = 0;
  std::uint64_t recycled = 0;
  std::uint32_t frame_segments = 0;  // last frame
};

// The map's live surfels with what the semantic mapping knows of each, for the labelled PLYs.
struct SurfelSemantics {
  std::vector<slam::Surfel> surfels;
  std::vector<std::uint32_t> labels;  // segment label resolved through merges; LabelTable::kNone where none
  std::vector<std::uint8_t> classes;  // the label's argmax (the surfel's own in surfel mode), 0 unknown
  std::vector<float> confidence;      // that class's probability, 0 where unknown
};

class SemanticMapping {
public:
  SemanticMapping(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t surfel_capacity,
                  SemanticConfig config = {});

  // Frame t: `frame` is SLAM's level 0 (vertices, normals) of this frame, `prob` the CNN's S̃
  // (N × cells floats) and `cnn_classes` its argmax per cell; `fused` whether SLAM fused the
  // frame at world_to_camera (a frame that failed tracking updates nothing in the map).
  // cnn_done: where the CNN's output is ready when it was submitted but not waited for (its
  // queue's timeline); the first submission waits for it on the device.
  void process(const slam::FrameLevel& frame, cnn::TensorView prob, const gpu::Buffer& cnn_classes,
               slam::SurfelMap& map, const glm::mat4& world_to_camera, bool fused,
               std::optional<gpu::TimelinePoint> cnn_done = std::nullopt);

  // The class per pixel (0 = unknown) seen from world_to_camera — of the map, or in frame mode
  // of the last CNN output; for evaluation right after process() and for pictures.
  std::vector<std::uint8_t> class_map(slam::SurfelMap& map, const glm::mat4& world_to_camera);
  // The segment label per pixel (LabelTable::kNone where none) from world_to_camera.
  std::vector<std::uint32_t> label_map(slam::SurfelMap& map, const glm::mat4& world_to_camera);
  // Each surfel's class (its label's argmax, or its own in surfel mode) and class probability:
  // the map's live surfels in order.
  std::pair<std::vector<std::uint8_t>, std::vector<float>> surfel_classes(slam::SurfelMap& map);
  // The live surfels with their labels, classes and class probabilities (one download of each).
  SurfelSemantics surfel_semantics(slam::SurfelMap& map);

  // Bytes held for class probabilities: segment-wise (labels in use × (N + 1) floats) and what
  // the per-surfel baseline holds or would hold for `surfels` surfels (N floats each).
  std::size_t prob_bytes_segment() const;
  std::size_t prob_bytes_surfel(std::uint32_t surfels) const;

  const SemanticCounts& counts() const { return counts_; }
  const gpu::StageStatistics& stage_statistics() const { return stats_; }
  const SemanticConfig& config() const { return config_; }
  segment::LabelTable& labels() { return table_; }

private:
  void run_segment_mode(const slam::FrameLevel& frame, const gpu::Buffer& cnn_classes, slam::SurfelMap& map,
                        const glm::mat4& world_to_camera, bool fused);
  // Submits the recording and waits for it; the frame's first submission also waits for the CNN.
  void submit_and_wait();
  void run_surfel_mode(slam::SurfelMap& map, const glm::mat4& world_to_camera, bool fused);
  void follow_compaction(gpu::CommandStream& s, slam::SurfelMap& map);
  void upload_resolve();
  void apply_merges(const std::vector<std::pair<std::uint32_t, std::uint32_t>>& merges);
  void recycle();
  // Downloads the label table's P and Γ, lets `edit` change them, uploads them again (merges and
  // recycling are rare and touch few labels; the table is a few hundred kB).
  void edit_probabilities(const std::function<void(std::vector<float>& P, std::vector<float>& gamma)>& edit);
  std::vector<std::uint8_t> download_classes();

  SemanticConfig config_;
  ImageSize size_, cells_;
  glm::vec4 intrinsics_;
  segment::GeometricEdges geometric_edges_;
  segment::SemanticEdges semantic_edges_;
  segment::Components components_;
  segment::LabelWrite label_write_;
  semantic::SegmentFusion fusion_;
  semantic::SemanticRender render_;
  std::optional<semantic::SurfelFusion> surfel_fusion_;  // surfel mode only
  segment::LabelTable table_;
  semantic::LabelProbabilities probabilities_;
  slam::RenderTarget view_;  // the map at a pose, every confidence, for labels and classes
  gpu::TypedBuffer<float> prob_;
  gpu::TypedBuffer<std::uint32_t> geometric_, filtered_, edges_, segments_, area_, rendered_, frame_labels_,
      resolve_, holders_, classes_;
  gpu::TypedBuffer<float> class_prob_;
  gpu::CommandStream stream_;
  std::optional<gpu::TimelinePoint> cnn_done_;  // until the frame's first submission
  gpu::StageStatistics stats_;
  SemanticCounts counts_;
  std::uint64_t compactions_seen_ = 0;
  std::uint32_t frame_ = 0;
};

}  // namespace semap::pipeline
