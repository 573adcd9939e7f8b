#include "io/synth_render.hpp"

#include "io/synth_random.hpp"

#include <algorithm>
#include <cmath>

namespace semap::io::synth {

namespace {

// ---- procedural textures ------------------------------------------------------------------

// A cheap 32-bit lattice hash in [0, 1) (texture noise needs speed, not statistical quality).
float lattice(std::int64_t x, std::int64_t y, std::uint32_t seed) {
  std::uint32_t h = std::uint32_t(x) * 0x8da6b343u ^ std::uint32_t(y) * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 15, h *= 0x2c1b3c6du, h ^= h >> 12, h *= 0x297a2d39u, h ^= h >> 15;
  return float(h >> 8) * (1.0f / 16777216.0f);
}

// Value noise in [0, 1], smooth between integer lattice points.
float value_noise(float x, float y, std::uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const auto ix = std::int64_t(fx), iy = std::int64_t(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx), ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = lattice(ix, iy, seed), b = lattice(ix + 1, iy, seed);
  const float c = lattice(ix, iy + 1, seed), d = lattice(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Three octaves, roughly in [-1, 1].
float fbm(float x, float y, std::uint32_t seed) {
  return (value_noise(x, y, seed) * 0.57f + value_noise(2.03f * x, 2.03f * y, seed + 1) * 0.29f +
          value_noise(4.1f * x, 4.1f * y, seed + 2) * 0.14f) * 2.0f - 1.0f;
}

glm::vec3 albedo(const Material& m, glm::vec2 uv, float world_z) {
  const float s = m.scale;
  switch (m.pattern) {
    case Pattern::plain:
    case Pattern::grain:
      return m.base * (1.0f + m.contrast * fbm(uv.x * s, uv.y * s, m.seed));
    case Pattern::stripes: {
      const float t = uv.x * s - std::floor(uv.x * s);
      return (t < 0.5f ? m.base : m.second) * (1.0f + 0.03f * fbm(uv.x * 3.0f, uv.y * 3.0f, m.seed));
    }
    case Pattern::wood: {
      // Planks across v with their own tint, grain along u warped by noise.
      const float plank_w = 0.16f;
      const float pv = uv.y / plank_w;
      const float plank = std::floor(pv);
      const float tint = 1.0f + 0.25f * (lattice(std::int64_t(plank), 7, m.seed) - 0.5f);
      const float grain = 0.5f + 0.5f * std::sin(s * (uv.y + 0.05f * fbm(uv.x * 2.0f, uv.y * 8.0f, m.seed)) * 6.2831853f);
      glm::vec3 c = glm::mix(m.base, m.second, m.contrast * grain) * tint;
      if (pv - plank < 0.03f) c *= 0.6f;  // groove between planks
      return c;
    }
    case Pattern::fabric: {
      const float weave = std::sin(uv.x * s * 6.0f) * std::sin(uv.y * s * 6.0f);
      const float blotch = value_noise(uv.x * 3.0f, uv.y * 3.0f, m.seed);
      glm::vec3 c = glm::mix(m.base, m.second, 0.35f * blotch);
      return c * (1.0f + m.contrast * (0.5f * weave + fbm(uv.x * s, uv.y * s, m.seed + 3)));
    }
    case Pattern::carpet:
      return glm::mix(m.base, m.second, value_noise(uv.x * 2.0f, uv.y * 2.0f, m.seed)) *
             (1.0f + m.contrast * (lattice(std::int64_t(uv.x * s), std::int64_t(uv.y * s), m.seed) - 0.5f));
    case Pattern::tiles: {
      const float gx = uv.x * s, gy = uv.y * s;
      const float lx = gx - std::floor(gx), ly = gy - std::floor(gy);
      if (lx < 0.03f || ly < 0.03f) return m.second;  // grout
      const float tile = lattice(std::int64_t(std::floor(gx)), std::int64_t(std::floor(gy)), m.seed);
      return m.base * (1.0f + 0.15f * (tile - 0.5f)) * (1.0f + m.contrast * 0.3f * fbm(gx * 3.0f, gy * 3.0f, m.seed));
    }
    case Pattern::picture: {
      const float a = 0.5f + 0.5f * fbm(uv.x * s, uv.y * s, m.seed);
      const float b = 0.5f + 0.5f * fbm(uv.x * s * 1.7f + 5.0f, uv.y * s * 1.7f, m.seed + 11);
      const glm::vec3 third(lattice(1, 2, m.seed), lattice(3, 4, m.seed), lattice(5, 6, m.seed));
      const glm::vec3 c = glm::mix(glm::mix(m.base, m.second, a), third, b * b);
      return glm::mix(glm::vec3(glm::dot(c, glm::vec3(0.33f))), c, m.contrast);
    }
    case Pattern::screen:
      return glm::mix(m.base, m.second, std::clamp(0.5f + 0.8f * (uv.x - uv.y) * 0.5f, 0.0f, 1.0f));
    case Pattern::outdoors: {
      // Sky above a skyline of trees and houses that rises and falls along the window.
      const float skyline = 1.4f + 0.6f * fbm(uv.x * m.scale * 0.7f, 0.0f, m.seed);
      if (world_z < skyline) return m.second * (0.7f + 0.5f * fbm(uv.x * 8.0f, world_z * 8.0f, m.seed + 5) * m.contrast + 0.3f);
      const float cloud = std::clamp(fbm(uv.x * 1.5f, world_z * 3.0f, m.seed + 9), 0.0f, 1.0f);
      return glm::mix(m.base, glm::vec3(1.0f), cloud * m.contrast);
    }
  }
  return m.base;
}

}  // namespace

RenderedFrame render(const Room& room, const Intrinsics& k, const Eigen::Isometry3d& camera_to_world,
                     std::uint64_t frame_seed, const RenderOptions& options) {
  const int w = k.width, h = k.height;
  const Eigen::Matrix3d Rd = camera_to_world.linear();
  const Eigen::Vector3d td = camera_to_world.translation();
  glm::mat3 R;  // camera-to-world rotation, column-major: R[c] is camera axis c in the world
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) R[c][r] = float(Rd(r, c));
  const glm::mat3 Rt = glm::transpose(R);
  const glm::vec3 eye(float(td.x()), float(td.y()), float(td.z()));

  // ---- rasterise: nearest face per pixel by interpolated inverse depth ----------------------
  std::vector<float> inv_z(std::size_t(w) * h, 0.0f);
  std::vector<std::int32_t> face_of(std::size_t(w) * h, -1);
  constexpr float near_z = 0.02f;
  std::vector<glm::vec4> plane_cam(room.faces.size());  // (normal, offset) in camera coordinates
  for (std::size_t fi = 0; fi < room.faces.size(); ++fi) {
    const Face& f = room.faces[fi];
    if (glm::dot(f.normal, eye - f.corners[0]) <= 1e-6f) continue;  // back face or edge-on
    const glm::vec3 nc = Rt * f.normal;
    std::array<glm::vec3, 9> in{}, clipped{};
    for (int i = 0; i < f.count; ++i) in[i] = Rt * (f.corners[i] - eye);
    plane_cam[fi] = glm::vec4(nc, glm::dot(nc, in[0]));
    // Clip against the near plane (Sutherland-Hodgman, one plane).
    int n = 0;
    for (int i = 0; i < f.count; ++i) {
      const glm::vec3 a = in[i], b = in[(i + 1) % f.count];
      const bool ina = a.z >= near_z, inb = b.z >= near_z;
      if (ina) clipped[n++] = a;
      if (ina != inb && n < 9) clipped[n++] = a + (b - a) * ((near_z - a.z) / (b.z - a.z));
    }
    if (n < 3) continue;
    std::array<glm::vec3, 9> p{};  // screen x, y and 1/z
    float xmin = 1e30f, xmax = -1e30f, ymin = 1e30f, ymax = -1e30f;
    for (int i = 0; i < n; ++i) {
      const float iz = 1.0f / clipped[i].z;
      p[i] = {k.fx * clipped[i].x * iz + k.cx, k.fy * clipped[i].y * iz + k.cy, iz};
      xmin = std::min(xmin, p[i].x), xmax = std::max(xmax, p[i].x);
      ymin = std::min(ymin, p[i].y), ymax = std::max(ymax, p[i].y);
    }
    if (xmax < 0.0f || ymax < 0.0f || xmin > float(w - 1) || ymin > float(h - 1)) continue;
    for (int t = 1; t + 1 < n; ++t) {
      const glm::vec3 a = p[0], b = p[t], c = p[t + 1];
      const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      if (std::abs(area) < 1e-12f) continue;
      const float inv_area = 1.0f / area;
      const int x0 = std::max(0, int(std::ceil(std::min({a.x, b.x, c.x})))),
                x1 = std::min(w - 1, int(std::floor(std::max({a.x, b.x, c.x}))));
      const int y0 = std::max(0, int(std::ceil(std::min({a.y, b.y, c.y})))),
                y1 = std::min(h - 1, int(std::floor(std::max({a.y, b.y, c.y}))));
      for (int y = y0; y <= y1; ++y) {
        const float py = float(y);
        for (int x = x0; x <= x1; ++x) {
          const float px = float(x);
          // Barycentric weights; both windings accepted (the sign of the area normalises them).
          const float w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inv_area;
          const float w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inv_area;
          const float w2 = 1.0f - w0 - w1;
          if (w0 < -1e-6f || w1 < -1e-6f || w2 < -1e-6f) continue;
          const float iz = w0 * a.z + w1 * b.z + w2 * c.z;
          const std::size_t i = std::size_t(y) * w + x;
          if (iz > inv_z[i]) inv_z[i] = iz, face_of[i] = std::int32_t(fi);
        }
      }
    }
  }

  // ---- per-pixel surface, material and light --------------------------------------------
  RenderedFrame out;
  out.clean_depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(0));
  out.labels = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  out.face = cv::Mat(h, w, CV_32SC1);
  cv::Mat linear(h, w, CV_32FC3, cv::Scalar(0, 0, 0));
  cv::Mat incidence(h, w, CV_32FC1, cv::Scalar(0)), dropout(h, w, CV_32FC1, cv::Scalar(0));
  const glm::vec3 size = room.size;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + x;
      const std::int32_t fi = face_of[i];
      out.face.at<std::int32_t>(y, x) = fi;
      if (fi < 0) continue;
      const Face& f = room.faces[std::size_t(fi)];
      const Material& m = room.materials[f.material];
      const glm::vec3 ray((float(x) - k.cx) / k.fx, (float(y) - k.cy) / k.fy, 1.0f);
      const glm::vec4 pl = plane_cam[std::size_t(fi)];
      const float denom = glm::dot(glm::vec3(pl), ray);
      float z = denom < -1e-7f ? pl.w / denom : 1.0f / inv_z[i];  // exact hit of the face's plane
      if (!(z > 0.0f) || z > 1.0f / inv_z[i] * 1.5f) z = 1.0f / inv_z[i];
      out.clean_depth.at<float>(y, x) = z;
      out.labels.at<std::uint8_t>(y, x) = f.cls;
      const glm::vec3 pw = eye + R * (ray * z);
      const glm::vec3 dir = glm::normalize(pw - eye);
      incidence.at<float>(y, x) = std::abs(glm::dot(dir, f.normal));
      const glm::vec2 uv(glm::dot(pw - f.origin, f.u_axis), glm::dot(pw - f.origin, f.v_axis));
      const glm::vec3 srgb_albedo = glm::clamp(albedo(m, uv, pw.z), glm::vec3(0.0f), glm::vec3(1.0f));
      const glm::vec3 a = srgb_albedo * srgb_albedo;  // material colours are picked in display space
      // Dark surfaces return too little of the projector's pattern: no reading on most of them.
      const float lum = glm::dot(srgb_albedo, glm::vec3(0.3f, 0.55f, 0.15f));
      const float dark = std::clamp((0.12f - lum) / 0.08f, 0.0f, 1.0f) * 0.85f;
      dropout.at<float>(y, x) = f.no_depth ? 1.0f : std::max(m.depth_dropout, dark);

      // Contact darkening near the room's corners and the floor (a cheap ambient-occlusion stand-in).
      float occlusion = 1.0f;
      for (const float d : {pw.z, size.z - pw.z, pw.x, size.x - pw.x, pw.y, size.y - pw.y})
        if (d > 0.003f && d < 0.3f) occlusion *= 1.0f - 0.35f * (1.0f - d / 0.3f) * (1.0f - d / 0.3f);
      glm::vec3 light = room.ambient * occlusion;
      glm::vec3 specular(0.0f);
      for (const Light& l : room.lights) {
        const glm::vec3 to = l.position - pw;
        const float dist2 = glm::dot(to, to), inv_d = 1.0f / std::sqrt(dist2);
        const glm::vec3 ldir = to * inv_d;
        const float ndl = glm::dot(f.normal, ldir);
        if (ndl <= 0.0f) continue;
        const glm::vec3 radiance = l.colour / (1.0f + 0.25f * dist2);
        light += radiance * ndl;
        if (m.gloss > 0.0f) {
          const float ndh = std::max(0.0f, glm::dot(f.normal, glm::normalize(ldir - dir)));
          const float p2 = ndh * ndh, p4 = p2 * p2, p8 = p4 * p4, p16 = p8 * p8;
          specular += radiance * (m.gloss * p16 * p16);
        }
      }
      const glm::vec3 c = glm::mix(a * light + specular, a * 1.1f, m.emissive);
      linear.at<cv::Vec3f>(y, x) = cv::Vec3f(c.r, c.g, c.b);
    }

  // ---- sensors ------------------------------------------------------------------------------
  const bool noise = options.sensor_noise;
  const double exposure = 1.0 + (noise ? options.camera.exposure_variation * (2.0 * unit(hash(frame_seed, 77)) - 1.0) : 0.0);
  out.rgb = camera_image(linear, hash(frame_seed, 1), exposure, options.camera, noise);
  if (noise) {
    out.depth = kinect_depth(out.clean_depth, incidence, dropout, k.fx, hash(frame_seed, 2), options.kinect);
  } else {
    out.depth = out.clean_depth.clone();
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (dropout.at<float>(y, x) >= 1.0f) out.depth.at<float>(y, x) = 0.0f;  // glass never returns
  }
  return out;
}

}  // namespace semap::io::synth
