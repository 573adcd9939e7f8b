// Materials of the synthetic rooms: per-class distributions of pattern, colour and gloss drawn
// from the room's random stream.
#pragma once

#include "io/synth_random.hpp"
#include "io/synth_scene.hpp"

namespace semap::io::synth {

// Hue, saturation, value in [0, 1] (hue wraps) to linear RGB.
glm::vec3 hsv(float h, float s, float v);

// Per-class appearance distributions. They overlap on purpose (white furniture on white walls,
// wooden tables and wooden floors, fabric chairs like sofas) so that colour alone does not
// decide the class.
struct Palette {
  Rng& r;

  Material wall();
  Material wood();
  Material painted();
  Material fabric(float s_lo = 0.05f, float s_hi = 0.7f, float v_lo = 0.2f, float v_hi = 0.85f);
  Material furniture();
  Material floor();
  Material ceiling();
  Material vivid();  // books, clutter
  Material picture();
  Material screen(bool on);
  Material outdoors();
};

}  // namespace semap::io::synth
