// Kernel io/synth_raycast: the synthetic renderer's geometry pass (depth and face per pixel) as a
// brute-force ray cast on the Vulkan device, with its CPU reference. It exists to measure the
// device path against the CPU rasteriser; `semap synth` renders on the CPU (RESULTS.md, io).
#pragma once

#include "gpu/command_stream.hpp"
#include "gpu/shader_math.hpp"
#include "io/frame_source.hpp"
#include "io/synth_scene.hpp"

namespace semap::shader {
#include "common/synth_raycast.glsl"
}  // namespace semap::shader

SEMAP_STD430_SIZE(semap::shader::SynthTriangle, 48);
SEMAP_STD430_SIZE(semap::shader::RaycastParams, 96);
SEMAP_STD430_OFFSET(semap::shader::RaycastParams, width, 80);

namespace semap::io::synth {

// The room's polygons as triangle fans (w of the first corner = face index).
std::vector<shader::SynthTriangle> triangulate(const Room& room);
shader::RaycastParams raycast_params(const Intrinsics& k, const Eigen::Isometry3d& camera_to_world,
                                     std::uint32_t triangles);

class SynthRaycast {
public:
  explicit SynthRaycast(gpu::Context& ctx);
  // depth_out: width*height floats, face_out: width*height int32.
  void record(gpu::CommandStream& s, const gpu::Buffer& triangles, gpu::Buffer& depth_out, gpu::Buffer& face_out,
              const shader::RaycastParams& params) const;

private:
  gpu::TypedKernel<shader::RaycastParams> kernel_;
};

void synth_raycast_cpu(std::span<const shader::SynthTriangle> triangles, const shader::RaycastParams& params,
                       std::span<float> depth_out, std::span<std::int32_t> face_out);

}  // namespace semap::io::synth
