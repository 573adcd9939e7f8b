#include "io/synth_palette.hpp"

#include <cmath>

namespace semap::io::synth {

glm::vec3 hsv(float h, float s, float v) {
  h = h - std::floor(h);
  const float c = v * s, x = c * (1.0f - std::abs(std::fmod(h * 6.0f, 2.0f) - 1.0f)), m = v - c;
  glm::vec3 rgb;
  switch (int(h * 6.0f) % 6) {
    case 0: rgb = {c, x, 0}; break;
    case 1: rgb = {x, c, 0}; break;
    case 2: rgb = {0, c, x}; break;
    case 3: rgb = {0, x, c}; break;
    case 4: rgb = {x, 0, c}; break;
    default: rgb = {c, 0, x}; break;
  }
  return rgb + glm::vec3(m);
}

Material Palette::wall() {
  Material m;
  m.pattern = r.chance(0.25f) ? Pattern::stripes : Pattern::plain;
  m.base = hsv(r.uniform(), r.uniform(0.0f, 0.28f), r.uniform(0.55f, 0.95f));
  m.second = m.base * r.uniform(0.85f, 0.97f);
  m.scale = m.pattern == Pattern::stripes ? r.uniform(4.0f, 12.0f) : r.uniform(1.0f, 4.0f);
  m.contrast = r.uniform(0.03f, 0.09f);
  return m;
}

Material Palette::wood() {
  Material m;
  m.pattern = Pattern::wood;
  m.base = hsv(r.uniform(0.03f, 0.11f), r.uniform(0.35f, 0.7f), r.uniform(0.25f, 0.75f));
  m.second = m.base * r.uniform(0.6f, 0.85f);
  m.scale = r.uniform(8.0f, 25.0f);
  m.contrast = r.uniform(0.2f, 0.5f);
  m.gloss = r.uniform(0.0f, 0.25f);
  return m;
}

Material Palette::painted() {
  Material m;
  m.pattern = Pattern::grain;
  const float k = r.uniform();
  if (k < 0.35f) m.base = hsv(r.uniform(), r.uniform(0.0f, 0.1f), r.uniform(0.75f, 0.95f));       // white
  else if (k < 0.55f) m.base = hsv(r.uniform(), r.uniform(0.0f, 0.1f), r.uniform(0.08f, 0.35f));  // dark
  else m.base = hsv(r.uniform(), r.uniform(0.1f, 0.6f), r.uniform(0.3f, 0.85f));
  m.second = m.base * 0.9f;
  m.scale = r.uniform(20.0f, 60.0f);
  m.contrast = r.uniform(0.02f, 0.08f);
  m.gloss = r.uniform(0.05f, 0.4f);
  return m;
}

Material Palette::fabric(float s_lo, float s_hi, float v_lo, float v_hi) {
  Material m;
  m.pattern = Pattern::fabric;
  m.base = hsv(r.uniform(), r.uniform(s_lo, s_hi), r.uniform(v_lo, v_hi));
  m.second = r.chance(0.3f) ? hsv(r.uniform(), r.uniform(0.1f, 0.6f), r.uniform(0.3f, 0.9f)) : m.base * 0.8f;
  m.scale = r.uniform(30.0f, 90.0f);
  m.contrast = r.uniform(0.05f, 0.2f);
  return m;
}

Material Palette::furniture() {
  return r.chance(0.5f) ? wood() : painted();
}

Material Palette::floor() {
  const float k = r.uniform();
  if (k < 0.5f) {
    Material m = wood();
    m.scale = r.uniform(4.0f, 10.0f);
    return m;
  }
  Material m;
  if (k < 0.75f) {
    m.pattern = Pattern::tiles;
    m.base = hsv(r.uniform(0.0f, 0.15f), r.uniform(0.0f, 0.3f), r.uniform(0.35f, 0.9f));
    m.second = m.base * r.uniform(0.5f, 0.8f);
    m.scale = 1.0f / r.uniform(0.3f, 0.6f);
    m.gloss = r.uniform(0.1f, 0.4f);
  } else {
    m.pattern = Pattern::carpet;
    m.base = hsv(r.uniform(), r.uniform(0.05f, 0.5f), r.uniform(0.15f, 0.6f));
    m.second = m.base * 0.7f;
    m.scale = r.uniform(40.0f, 100.0f);
  }
  m.contrast = r.uniform(0.1f, 0.3f);
  return m;
}

Material Palette::ceiling() {
  Material m;
  m.pattern = Pattern::plain;
  m.base = hsv(r.uniform(), r.uniform(0.0f, 0.08f), r.uniform(0.75f, 0.95f));
  m.second = m.base * 0.95f;
  m.scale = r.uniform(1.0f, 3.0f);
  m.contrast = 0.04f;
  return m;
}

Material Palette::vivid() {
  Material m;
  m.pattern = r.chance(0.5f) ? Pattern::grain : Pattern::plain;
  m.base = hsv(r.uniform(), r.uniform(0.2f, 0.95f), r.uniform(0.15f, 0.95f));
  m.second = hsv(r.uniform(), r.uniform(0.0f, 0.9f), r.uniform(0.2f, 0.95f));
  m.scale = r.uniform(5.0f, 40.0f);
  m.contrast = r.uniform(0.05f, 0.3f);
  m.gloss = r.uniform(0.0f, 0.5f);
  return m;
}

Material Palette::picture() {
  Material m;
  m.pattern = Pattern::picture;
  m.base = hsv(r.uniform(), r.uniform(0.2f, 0.9f), r.uniform(0.3f, 0.95f));
  m.second = hsv(r.uniform(), r.uniform(0.2f, 0.9f), r.uniform(0.1f, 0.8f));
  m.scale = r.uniform(1.5f, 6.0f);
  m.contrast = r.uniform(0.4f, 1.0f);
  m.gloss = r.uniform(0.0f, 0.2f);
  return m;
}

Material Palette::screen(bool on) {
  Material m;
  if (on) {
    m = picture();
    m.emissive = 1.0f;
  } else {
    m.pattern = Pattern::screen;
    m.base = glm::vec3(r.uniform(0.01f, 0.05f));
    m.second = glm::vec3(r.uniform(0.08f, 0.18f));
    m.gloss = 0.6f;
  }
  m.depth_dropout = r.uniform(0.1f, 0.4f);
  return m;
}

Material Palette::outdoors() {
  Material m;
  m.pattern = Pattern::outdoors;
  m.base = hsv(r.uniform(0.52f, 0.62f), r.uniform(0.1f, 0.5f), r.uniform(0.8f, 1.0f));  // sky
  m.second = hsv(r.uniform(0.2f, 0.4f), r.uniform(0.2f, 0.6f), r.uniform(0.2f, 0.55f));  // trees / houses
  m.scale = r.uniform(1.0f, 3.0f);
  m.contrast = r.uniform(0.3f, 0.9f);
  m.emissive = 1.0f;
  return m;
}

}  // namespace semap::io::synth
