// Kernel io/synth_raycast against its CPU reference, and against the CPU rasteriser that `semap
// synth` uses (an independent implementation of the same geometry).
#include "io/synth_raycast.hpp"
#include "io/synth_source.hpp"
#include "support/compare.hpp"
#include "support/gpu_fixture.hpp"

namespace semap::io::synth {
namespace {

using SynthRaycastTest = semap::test::GpuTest;

TEST_F(SynthRaycastTest, MatchesCpuReferenceAndRasteriser) {
  SynthOptions o;
  o.seed = 11;
  o.width = 127, o.height = 61;
  o.render.sensor_noise = false;
  const SyntheticSource src(o);
  const auto triangles = triangulate(src.room());
  const std::size_t pixels = 127 * 61;
  gpu::TypedBuffer<shader::SynthTriangle> tri_buf(ctx(), triangles.size(), "synth triangles");
  gpu::TypedBuffer<float> depth(ctx(), pixels, "raycast depth");
  gpu::TypedBuffer<std::int32_t> face(ctx(), pixels, "raycast face");
  tri_buf.upload(triangles);
  const SynthRaycast kernel(ctx());
  gpu::CommandStream s(ctx());
  for (std::size_t frame : {0u, 150u}) {
    depth.poison();
    face.poison();
    const auto p = raycast_params(src.intrinsics(), src.pose_at(frame), std::uint32_t(triangles.size()));
    s.begin();
    kernel.record(s, tri_buf, depth, face, p);
    s.submit();
    s.wait();
    const auto gpu_depth = depth.download();
    const auto gpu_face = face.download();
    std::vector<float> cpu_depth(pixels);
    std::vector<std::int32_t> cpu_face(pixels);
    synth_raycast_cpu(triangles, p, cpu_depth, cpu_face);
    std::size_t same_face = 0, close_to_raster = 0;
    const auto raster = src.render_frame(frame);
    for (std::size_t i = 0; i < pixels; ++i) {
      if (gpu_face[i] == cpu_face[i]) {
        ++same_face;
        EXPECT_NEAR(gpu_depth[i], cpu_depth[i], 1e-4f * cpu_depth[i]) << "pixel " << i;
      }
      const float r = raster.clean_depth.at<float>(int(i / 127), int(i % 127));
      if (std::abs(gpu_depth[i] - r) < 1e-3f * r + 1e-4f) ++close_to_raster;
    }
    // Float rounding may flip pixels whose centre lies on a shared edge; nothing else.
    EXPECT_GT(double(same_face), 0.999 * double(pixels)) << same_face << " of " << pixels;
    EXPECT_GT(double(close_to_raster), 0.995 * double(pixels)) << close_to_raster << " of " << pixels;
  }
}

}  // namespace
}  // namespace semap::io::synth
