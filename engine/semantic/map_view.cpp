#include "semantic/map_view.hpp"

namespace semap::semantic {

MapView::MapView(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, float footprint_px, float min_conf)
    : size_(size), intrinsics_(intrinsics), footprint_(footprint_px), min_conf_(min_conf), own_(ctx, size, intrinsics) {}

bool MapView::fits(const slam::RenderedView& v, const slam::SurfelMap& map, const glm::mat4& world_to_camera) const {
  return v.target && v.target->size == size_ && v.target->intrinsics == intrinsics_ &&
         v.world_to_camera == world_to_camera && v.min_conf == min_conf_ && v.max_footprint_px == footprint_ &&
         v.map_version == map.version();
}

const slam::RenderTarget& MapView::record(gpu::CommandStream& s, slam::SurfelMap& map, const glm::mat4& world_to_camera,
                                          const slam::RenderedView* offered) {
  if (offered && fits(*offered, map, world_to_camera)) offered_ = *offered;
  if (offered_ && fits(*offered_, map, world_to_camera)) {
    ++offered_used_;
    return *offered_->target;
  }
  if (own_view_ && fits(*own_view_, map, world_to_camera)) {
    ++own_reused_;
    return own_;
  }
  own_view_ = map.record_render(s, own_, world_to_camera, min_conf_, footprint_).target;
  ++drawn_;
  return own_;
}

}  // namespace semap::semantic
