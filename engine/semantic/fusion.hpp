// Fusing the CNN's class probabilities into the map (DESIGN.md "Probability fusion", "Per-surfel
// baseline"; the paper's Table 1 comparisons): one interface, one implementation per mode,
// chosen once at construction (make_fusion).
//   segment    the method: frame segments take or merge the map's labels, surfels take their
//              segment's label, each label fuses the CNN's 8×8 blocks into its (P, Γ)
//   geometric  the same with B = B^g ("Ours-Geometric-Only"; the segmenter's config says so)
//   surfel     SemanticFusion's recursive Bayesian update of N probabilities per surfel
//   frame      the CNN alone, no map
// Implementations record into a stream they are given and never submit: a frame is one pass,
// or two with a host step between them (label propagation), sequenced by the caller.
#pragma once

#include "base/image_size.hpp"
#include "gpu/command_stream.hpp"
#include "segment/label_propagation.hpp"
#include "segment/segmenter.hpp"
#include "slam/surfel_map.hpp"

#include <glm/glm.hpp>

#include <memory>
#include <string_view>
#include <vector>

namespace semap::semantic {

enum class FusionMode { segment, geometric, surfel, frame };
FusionMode parse_mode(std::string_view name);  // throws naming the valid modes
const char* mode_name(FusionMode mode);

struct FusionConfig {
  FusionMode mode = FusionMode::segment;
  std::uint32_t label_capacity = 16384;
  std::uint32_t cell = 8;  // CNN output stride
  segment::PropagationConfig propagation{};
  std::uint32_t max_label_confidence = 10;
  // Refuse to unite two labels that each hold a different class with at least this confidence Γ
  // (semantic/map_labels.hpp, settled_classes_differ); 0 (the default): merges as Tateno et al.
  // At 4 it refused 3 of 47 and 16 of 79 merges on two validation rooms and cost 0.4–0.6 points
  // of pixel average (benchmarks/RESULTS.md, issue 12): merges were not where the map lost.
  float merge_veto_gamma = 0.0f;
  std::uint32_t recycle_interval = 30;  // frames between label recycling passes (0: never)
  float render_footprint_px = 1.5f;     // splat radius cap of the label and class renderings
};

struct FusionCounts {
  std::uint32_t labels = 0;          // labels in use
  std::uint64_t labels_refused = 0;  // new labels refused: the table was full
  std::uint64_t merges = 0;
  std::uint64_t merges_vetoed = 0;   // refused: the two labels hold different settled classes
  std::uint64_t recycled = 0;
  std::uint32_t frame_segments = 0;  // last frame
};

// What one frame's fusion reads.
struct FusionFrame {
  const gpu::Buffer& prob;                       // S̃: N × cells floats (NCHW)
  const gpu::Buffer& cnn_classes;                // its argmax per cell
  const segment::Segmenter* segmenter = nullptr; // this frame's segments, when needs_segments()
  slam::SurfelMap& map;
  glm::mat4 world_to_camera{1.0f};
  bool fused = false;                            // SLAM fused the frame (a failed frame changes no label)
  // A rendering of the map that SLAM drew at world_to_camera after fusing the frame (its label
  // view), used instead of drawing the map again where it is the one a mode needs (MapView).
  const slam::RenderedView* view = nullptr;
};

// The map's live surfels with what the fusion knows of each, for the labelled PLYs.
struct SurfelSemantics {
  std::vector<slam::Surfel> surfels;
  std::vector<std::uint32_t> labels;  // segment label resolved through merges; segment::LabelTable::kNone where none
  std::vector<std::uint8_t> classes;  // the label's argmax (the surfel's own in surfel mode), 0 unknown
  std::vector<float> confidence;      // that class's probability, 0 where unknown
};

class MapFusion {
public:
  virtual ~MapFusion() = default;
  virtual FusionMode mode() const = 0;
  // The caller records the frame's segmentation before record() only when this is true.
  virtual bool needs_segments() const { return false; }

  // One frame: record() the first pass; once it completed, host_step() (true: a second pass
  // follows, recorded by record_second() into a fresh recording); once the last pass
  // completed, finish(). Host work is timed into host_times as stages of its own.
  virtual void record(gpu::CommandStream& s, const FusionFrame& f) = 0;
  virtual bool host_step(const FusionFrame&, std::vector<gpu::StageTime>&) { return false; }
  virtual void record_second(gpu::CommandStream&, const FusionFrame&) {}
  virtual void finish(const FusionFrame&) {}

  // The class per pixel (0 unknown) seen from world_to_camera, of the map (in frame mode: of the
  // last CNN output): recorded into s, read once that submission completed.
  virtual void record_class_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) = 0;
  virtual std::vector<std::uint8_t> read_class_map() = 0;
  // The segment label per pixel (segment::LabelTable::kNone where none) seen from world_to_camera.
  virtual void record_label_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) = 0;
  virtual std::vector<std::uint32_t> read_label_map() = 0;
  // The live surfels with their labels and classes (downloads; the map must be idle).
  virtual SurfelSemantics surfel_semantics(slam::SurfelMap& map) = 0;

  // Bytes of segment-wise class probabilities held now (labels × (P, Γ)); 0 in the modes that
  // keep none. The per-surfel figure, held or not, is per_surfel_prob_bytes().
  virtual std::size_t segment_prob_bytes() const { return 0; }
  const FusionCounts& counts() const { return counts_; }

protected:
  FusionCounts counts_;
};

// The map's live surfels with no label, class or confidence yet (downloads; the map must be idle).
SurfelSemantics unlabelled_surfels(slam::SurfelMap& map);
// A label map with no label anywhere.
std::vector<std::uint32_t> no_labels(ImageSize size);

// Bytes the per-surfel baseline holds (or would hold) for `surfels` surfels: N floats each.
inline std::size_t per_surfel_prob_bytes(std::uint32_t surfels, std::uint32_t classes) {
  return std::size_t{surfels} * classes * sizeof(float);
}

// size: the frame; classes: N; surfel_capacity: the map's.
std::unique_ptr<MapFusion> make_fusion(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t classes,
                                       std::uint32_t surfel_capacity, const FusionConfig& config);

}  // namespace semap::semantic
