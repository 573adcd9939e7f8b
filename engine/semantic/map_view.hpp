// The map drawn at a pose for the semantic stage: every surfel of at least min_conf as a disc
// capped at footprint_px (FusionConfig::render_footprint_px), depth and index per pixel. SLAM
// draws such a view with its model maps at the pose it just fused (slam::SlamConfig::
// label_view_footprint_px, one pass over the surfels for both); a view offered so is used when
// it is the one wanted (same size, pose, settings and map version), and so is this object's own
// last drawing. Otherwise the map is drawn into its own target: other poses and sizes (pictures,
// `semap segment`) and runs without SLAM's view keep working as before.
#pragma once

#include "slam/surfel_map.hpp"

#include <optional>

namespace semap::semantic {

class MapView {
public:
  MapView(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, float footprint_px, float min_conf = 0.0f);

  // The target that holds the view at world_to_camera once `s` ran: `offered` when it fits (or,
  // with none offered, the last one offered while the map has not changed since: its owner
  // draws it again only after changing the map), else the own target, recorded into `s` unless
  // its last drawing fits.
  const slam::RenderTarget& record(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera,
                                   const slam::RenderedView* offered = nullptr);
  // Whether a view with these properties is the one wanted at world_to_camera of `map` now.
  bool fits(const slam::RenderedView& v, const slam::SurfelMap& map, const glm::mat4& world_to_camera) const;

  std::uint64_t drawn() const { return drawn_; }    // views drawn into the own target
  std::uint64_t offered_used() const { return offered_used_; }
  std::uint64_t own_reused() const { return own_reused_; }

private:
  ImageSize size_;
  glm::vec4 intrinsics_;
  float footprint_, min_conf_;
  slam::RenderTarget own_;
  std::optional<slam::RenderedView> own_view_;  // what the own target holds
  std::optional<slam::RenderedView> offered_;   // the last view offered and used
  std::uint64_t drawn_ = 0, offered_used_ = 0, own_reused_ = 0;
};

}  // namespace semap::semantic
