// Visibility of a map point against a rendering's closest depth (common/camera.glsl
// visible_at): visible within abs + rel · z behind it. Used by the stages that update what the
// camera sees (labels, per-surfel probabilities).
#pragma once

namespace semap::slam {

struct DepthTolerance {
  float abs = 0.02f;  // metres
  float rel = 0.02f;  // of the point's depth
};

}  // namespace semap::slam
