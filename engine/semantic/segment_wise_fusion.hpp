// Segment-wise fusion, the method (paper §III-C/D): each frame segment takes, merges or creates
// a map label (label propagation on the host), the visible surfels take their segment's label
// (segment/label_write), and every label fuses the CNN's 8×8 blocks of the label map L rendered
// after that update into its (P, Γ) (semantic/block_fusion, eqs. 5–8). Two passes per frame:
// the map's labels rendered at T_t, then the host's propagation, then the map update and fusion.
#pragma once

#include "segment/label_write.hpp"
#include "semantic/block_fusion.hpp"
#include "semantic/fusion.hpp"
#include "semantic/map_labels.hpp"
#include "semantic/map_view.hpp"
#include "semantic/semantic_render.hpp"

namespace semap::semantic {

class SegmentWiseFusion final : public MapFusion {
public:
  // mode: segment or geometric (they differ only in the segmenter's edges).
  SegmentWiseFusion(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t classes,
                    const FusionConfig& config);

  FusionMode mode() const override { return config_.mode; }
  bool needs_segments() const override { return true; }
  void record(gpu::CommandStream& s, const FusionFrame& f) override;
  bool host_step(const FusionFrame& f, std::vector<gpu::StageTime>& host_times) override;
  void record_second(gpu::CommandStream& s, const FusionFrame& f) override;
  void finish(const FusionFrame& f) override;

  void record_class_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) override;
  std::vector<std::uint8_t> read_class_map() override;
  void record_label_map(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera) override;
  std::vector<std::uint32_t> read_label_map() override;
  SurfelSemantics surfel_semantics(slam::SurfelMap& map) override;
  std::size_t segment_prob_bytes() const override { return labels_.prob_bytes(); }

  MapLabels& labels() { return labels_; }
  const MapView& view() const { return view_; }

private:
  // The view at world_to_camera (SLAM's when `offered` is it) and L from it.
  void record_render(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera,
                     const slam::RenderedView* offered = nullptr);

  FusionConfig config_;
  ImageSize size_;
  glm::vec4 intrinsics_;
  segment::LabelWrite label_write_;
  BlockFusion block_fusion_;
  SemanticRender render_;
  MapLabels labels_;
  MapView view_;                              // the map at a pose, every confidence
  const slam::RenderTarget* drawn_ = nullptr;  // the target holding the last view recorded
  gpu::TypedBuffer<std::uint32_t> rendered_, frame_labels_, holders_, classes_;
  gpu::TypedBuffer<float> class_prob_;
  std::uint32_t frame_ = 0;
  bool recycle_now_ = false;
};

}  // namespace semap::semantic
