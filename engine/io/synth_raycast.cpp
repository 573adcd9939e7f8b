#include "io/synth_raycast.hpp"

namespace semap::io::synth {

std::vector<shader::SynthTriangle> triangulate(const Room& room) {
  std::vector<shader::SynthTriangle> out;
  for (std::size_t fi = 0; fi < room.faces.size(); ++fi) {
    const Face& f = room.faces[fi];
    for (int k = 1; k + 1 < f.count; ++k)
      out.push_back({glm::vec4(f.corners[0], float(fi)), glm::vec4(f.corners[k], 0.0f), glm::vec4(f.corners[k + 1], 0.0f)});
  }
  return out;
}

shader::RaycastParams raycast_params(const Intrinsics& k, const Eigen::Isometry3d& camera_to_world,
                                     std::uint32_t triangles) {
  const Eigen::Matrix3d r = camera_to_world.linear();
  const Eigen::Vector3d t = camera_to_world.translation();
  auto col = [&](int c) { return glm::vec4(float(r(0, c)), float(r(1, c)), float(r(2, c)), 0.0f); };
  return {.cam_x = col(0),
          .cam_y = col(1),
          .cam_z = col(2),
          .eye = glm::vec4(float(t.x()), float(t.y()), float(t.z()), 1.0f),
          .intrinsics = glm::vec4(k.fx, k.fy, k.cx, k.cy),
          .width = std::uint32_t(k.width),
          .height = std::uint32_t(k.height),
          .triangles = triangles,
          .pad0 = 0u};
}

SynthRaycast::SynthRaycast(gpu::Context& ctx) : kernel_(ctx, kernels::io_synth_raycast, gpu::image_workgroup(ctx)) {}

void SynthRaycast::record(gpu::CommandStream& s, const gpu::Buffer& triangles, gpu::Buffer& depth_out,
                          gpu::Buffer& face_out, const shader::RaycastParams& p) const {
  const std::size_t pixels = std::size_t(p.width) * p.height;
  triangles.check_range(0, std::size_t(p.triangles) * sizeof(shader::SynthTriangle), "io/synth_raycast triangles");
  depth_out.check_range(0, pixels * 4, "io/synth_raycast depth");
  face_out.check_range(0, pixels * 4, "io/synth_raycast face");
  s.dispatch(kernel_, {gpu::reads(triangles), gpu::writes(depth_out), gpu::writes(face_out)}, p,
             kernel_.groups_for(p.width, p.height));
}

void synth_raycast_cpu(std::span<const shader::SynthTriangle> triangles, const shader::RaycastParams& p,
                       std::span<float> depth_out, std::span<std::int32_t> face_out) {
  const glm::vec3 o(p.eye);
  for (std::uint32_t y = 0; y < p.height; ++y)
    for (std::uint32_t x = 0; x < p.width; ++x) {
      const glm::vec3 d = shader::pixel_ray(p, float(x), float(y));
      float best = 1e30f;
      int face = -1;
      for (std::uint32_t i = 0; i < p.triangles; ++i) {
        const auto& t = triangles[i];
        const float hit = shader::ray_triangle(o, d, glm::vec3(t.a), glm::vec3(t.b), glm::vec3(t.c));
        if (hit > 0.0f && hit < best) best = hit, face = int(t.a.w);
      }
      const std::size_t idx = std::size_t(y) * p.width + x;
      depth_out[idx] = face >= 0 ? best : 0.0f;
      face_out[idx] = face;
    }
}

}  // namespace semap::io::synth
