// The surfel map (DESIGN.md "Surfel fusion", Keller et al. 2013): preallocated ping-pong surfel
// arrays with device-side counters, fusion of a preprocessed frame (each surfel offers itself to
// the pixels near where it lands at 4× the frame's resolution),
// removal of stale unstable surfels by compaction, and rendering at any pose into model maps
// (vertex, normal, colour, intensity and its gradient) for tracking and pictures. Kernels:
// slam/surfel_splat (or slam/surfel_splat64: one pass, where the device has 64-bit buffer
// atomics), slam/surfel_resolve (slam/surfel_resolve_packed after slam/surfel_splat64),
// slam/surfel_associate (slam/surfel_associate64 with 64-bit atomics), slam/surfel_fuse,
// slam/surfel_cleanup.
#pragma once

#include "gpu/buffer.hpp"
#include "gpu/command_stream.hpp"
#include "base/image_size.hpp"
#include "slam/intensity_gradient.hpp"
#include "slam/slam_params.hpp"

#include <cmath>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace semap::slam {

using Surfel = shader::Surfel;

struct SurfelMapConfig {
  std::uint32_t capacity = 2'000'000;  // 64 bytes each: 2M = 128 MB, within lavapipe's 128 MiB binding limit
  // Association: a surfel may take the measurement of a pixel whose index_scale² block of the 4×
  // grid, widened by search_margin index pixels on each side, holds the grid pixel it lands on
  // (common/surfel_fuse.glsl). Scale 1..5; margin ≤ scale, so a surfel has at most 3×3 pixels.
  std::uint32_t index_scale = 4;
  std::uint32_t search_margin = 3;
  float max_depth_diff_m = 0.01f;      // association: along-ray distance ≤ this + depth_diff_rel · depth
  float depth_diff_rel = 0.01f;
  // cos 37°: with Kinect-like depth noise at 320x240, cos 20° refused ~1 in 8 pixels of a frame
  // at its exact pose (noisy normals), each appending a duplicate surfel; 37° refuses ~1 in 20.
  float min_normal_cos = 0.8f;
  float sigma = 0.6f;                  // confidence α = exp(-γ²/2σ²)
  float coarsen_ratio = 1.5f;
  float stable_conf = 10.0f;           // c_stable
  std::uint32_t max_unseen = 30;       // t_max
  std::uint32_t cleanup_interval = 1;  // frames between removals of stale surfels
  // Rendering's depth range. Beyond the input's valid depth (PreprocessConfig::range, 8 m) on
  // purpose: a surfel fused at 8 m from one pose is further from the next, and must still render.
  float near_m = 0.1f;
  float far_m = 10.0f;
  // Splat in one pass with 64-bit atomics (slam/surfel_splat64) and associate in one pass
  // (slam/surfel_associate64) where the device has them; false: two passes of slam/surfel_splat
  // and slam/surfel_associate (the same pictures and fusion; tests run both).
  bool int64_atomics = true;
  // Read the map's large read-only inputs (the surfels in the one-pass splats, their resolve, the
  // association and the merge; the frame and the association in the fusion) through uniform texel
  // buffers where the device's texel views span them (on llvmpipe a texel fetch gathers, a
  // storage-buffer load loops over the SIMD lanes); false, or views too small: storage buffers,
  // the same results.
  bool texel_reads = true;
};

// Model maps rendered from the map at one pose (all in that camera's frame).
struct RenderTarget {
  RenderTarget(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics);
  ImageSize size;
  glm::vec4 intrinsics;
  gpu::TypedBuffer<std::uint32_t> depth;  // float bits of the winning depth
  gpu::TypedBuffer<std::uint32_t> index;  // winning surfel id, 0xFFFFFFFF empty
  gpu::TypedBuffer<glm::vec4> vertices;
  gpu::TypedBuffer<glm::vec4> normals;
  gpu::TypedBuffer<glm::vec4> colors;     // rgb, w = confidence (0 empty)
  gpu::TypedBuffer<float> intensity;      // -1 empty
  gpu::TypedBuffer<glm::vec4> gradient;   // (I, dI/dx, dI/dy, valid)
  gpu::TypedBuffer<std::int32_t> blend;   // summed blend shares, 5 per pixel (common/surfel_blend.glsl)
  gpu::TypedBuffer<std::uint64_t> packed; // slam/surfel_splat64's (depth bits << 32 | id) per pixel
};

// A second rendering recorded in the same pass over the surfels as record_render's target (same
// size, intrinsics and pose), of the surfels with confidence >= min_conf as discs capped at
// max_footprint_px (0: one pixel each). Only its depth and index are written.
struct SecondView {
  RenderTarget* target = nullptr;
  float min_conf = 0.0f;
  float max_footprint_px = 0.0f;
};

// What a target holds after a rendering, for a stage that may reuse it instead of drawing the map
// again: the depth and index of the surfels with confidence >= min_conf at world_to_camera, discs
// capped at max_footprint_px, of the map as it was at SurfelMap::version() == map_version.
struct RenderedView {
  const RenderTarget* target = nullptr;
  glm::mat4 world_to_camera{1.0f};
  float min_conf = 0.0f;
  float max_footprint_px = 0.0f;
  std::uint64_t map_version = 0;
};

struct SurfelCounts {
  std::uint32_t surfels = 0;
  std::uint64_t refused = 0;  // new surfels refused because the map was full (total)
  std::uint64_t removed = 0;  // stale unstable surfels removed (total)
};

class SurfelMap {
public:
  SurfelMap(gpu::Context& ctx, ImageSize frame_size, glm::vec4 intrinsics, SurfelMapConfig config = {});

  // Fuses the frame (level-0 camera-space vertices and normals, RGBA8 colour) seen from
  // camera_to_world at time `frame`: association against the map's current state, claim, merge, append.
  void record_fuse(gpu::CommandStream& s, const gpu::Buffer& vertices, const gpu::Buffer& normals,
                   const gpu::Buffer& rgba, const glm::mat4& camera_to_world, std::uint32_t frame);
  // Removes stale unstable surfels (compaction into the other array).
  void record_cleanup(gpu::CommandStream& s, std::uint32_t frame);
  // Renders surfels with confidence ≥ min_conf at world_to_camera into the target. blend_rel > 0
  // (at most 0.1): vertices and normals blended over the surfels within blend_rel · depth behind
  // each pixel's closest one (common/surfel_blend.glsl), for tracking; 0: the closest surfel's.
  // `second`: another target drawn in the same pass (its depth and index only). Returns what the
  // target (and second->target) will hold once the stream ran.
  struct Rendered {
    RenderedView target, second;
  };
  Rendered record_render(gpu::CommandStream& s, RenderTarget& target, const glm::mat4& world_to_camera,
                         float min_conf = 0.0f, float max_footprint_px = 2.0f, float blend_rel = 0.0f,
                         const SecondView* second = nullptr);
  // Counts the changes of the surfels' geometry and confidence (fusions, cleanups, uploads): a
  // rendering recorded at one version still shows the map while the version is the same.
  std::uint64_t version() const { return version_; }
  // Whether renderings splat and the fusion associates in one pass (64-bit atomics).
  bool one_pass_splat() const { return splat64_.has_value(); }
  // The fusion reads its inputs through texel views (SurfelMapConfig::texel_reads, and they fit).
  bool fuse_reads_texels() const { return fuse_texels_; }

  // After the stream that recorded the last fusion has been waited for: reads the counters.
  SurfelCounts sync();
  const SurfelCounts& counts() const { return counts_; }
  std::vector<Surfel> download();  // the live surfels (after sync)
  void upload(std::span<const Surfel> surfels);  // replaces the map (tests); device must be idle
  const SurfelMapConfig& config() const { return config_; }
  ImageSize frame_size() const { return frame_size_; }

  // The live surfel array (its first counts().surfels entries after sync()), for kernels of
  // other stages that read or label surfels (segment/label_write, semantic/*).
  gpu::Buffer& surfels() { return current(); }
  // The last compaction: remap()[id] is the new index of old surfel id, or 0xFFFFFFFF if removed,
  // for ids below remap_count(); compactions() counts them, so per-surfel data can follow.
  const gpu::Buffer& remap() const { return remap_; }
  std::uint32_t remap_count() const { return remap_count_; }
  std::uint64_t compactions() const { return compactions_; }

private:
  gpu::TypedBuffer<Surfel>& current() { return surfels_[current_]; }
  // slam/surfel_resolve_packed, through texel views where the target's packed words fit one.
  const gpu::TypedKernel<shader::SurfelRenderParams>& resolver(ImageSize target) const;
  // The two passes of slam/surfel_splat into depth and index (filled here).
  void record_splat_two_pass(gpu::CommandStream& s, gpu::Buffer& depth, gpu::Buffer& index,
                             shader::SurfelRenderParams p, std::array<std::uint32_t, 3> groups);

  gpu::Context& ctx_;
  SurfelMapConfig config_;
  ImageSize frame_size_;
  glm::vec4 intrinsics_;
  bool fuse_texels_;  // slam/surfel_fuse_texels rather than slam/surfel_fuse
  gpu::TypedKernel<shader::SurfelRenderParams> splat_;
  gpu::TypedKernel<shader::SurfelRenderParams> blend_;
  gpu::TypedKernel<shader::SurfelRenderParams> resolve_;
  std::optional<gpu::TypedKernel<shader::SurfelRenderParams>> splat64_, resolve_packed_;  // with int64 atomics
  std::optional<gpu::TypedKernel<shader::SurfelRenderParams>> resolve_packed_texels_;   // ... and texel views
  gpu::TypedKernel<shader::SurfelAssociateParams> associate_;  // slam/surfel_associate(64)(_texels)
  gpu::TypedKernel<shader::SurfelFuseParams> fuse_;
  gpu::TypedKernel<shader::SurfelCleanupParams> cleanup_;
  IntensityGradient gradient_;
  gpu::TypedBuffer<Surfel> surfels_[2];
  std::uint32_t current_ = 0;
  gpu::TypedBuffer<std::uint32_t> counters_;  // count[0], count[1], refused, removed
  gpu::TypedBuffer<std::uint32_t> claims_;
  gpu::TypedBuffer<std::uint32_t> remap_;
  std::uint32_t remap_count_ = 0;
  std::uint64_t compactions_ = 0;
  // Per frame pixel, its surfel's grid pixel: slam/surfel_associate64's packed words (grid pixel,
  // distance bits), or the grid pixels of the two-pass form beside its distances (one word,
  // unused, with 64-bit atomics).
  gpu::TypedBuffer<std::uint32_t> association_;
  gpu::TypedBuffer<std::uint32_t> association_distance_;
  gpu::TypedBuffer<std::uint32_t> front_;     // the least depth per pixel of the 4× grid (the depth pass)
  gpu::TypedBuffer<std::uint32_t> grid_ids_;  // the id of the surfel in front there, where it offered
  std::uint64_t version_ = 0;
  std::uint32_t upper_bound_ = 0;  // host bound on the live count while recorded work is pending
  SurfelCounts counts_;
};

// CPU reference of record_render's blended vertex and normal maps (w = 1 where drawn, 0 empty),
// for tests; the same fixed-point shares as the kernel.
struct BlendedModel {
  std::vector<glm::vec4> vertices, normals;
};
BlendedModel surfel_blend_cpu(std::span<const Surfel> surfels, ImageSize size, glm::vec4 intrinsics,
                              const glm::mat4& world_to_camera, float min_conf, float max_footprint_px, float near_m,
                              float far_m, float blend_rel);

// CPU reference of record_render's splatting (closest depth wins, lowest id on ties) for tests:
// the index image of `surfels` at world_to_camera.
std::vector<std::uint32_t> surfel_splat_cpu(std::span<const Surfel> surfels, ImageSize size, glm::vec4 intrinsics,
                                            const glm::mat4& world_to_camera, float min_conf, float max_footprint_px,
                                            float near_m, float far_m);

// CPU reference of record_fuse for tests: the association and the fusion's two passes with the
// same common/surfel_fuse.glsl steps. The map's surfels keep their
// slots (merged in place); new surfels are listed in pixel order with their pixel, ignoring the
// capacity, because the kernel's atomic append gives them slots in no defined order and, once the
// map is full, refuses an undefined subset of them.
struct FuseReference {
  std::vector<Surfel> surfels;               // the input map after merging, slot for slot
  std::vector<Surfel> appended;              // a new surfel for each valid pixel without a match
  std::vector<std::uint32_t> appended_from;  // the pixel each appended surfel came from
  std::size_t merged = 0;      // pixels that updated their surfel ...
  std::size_t coarser = 0;     // ... of which only confidence and time (a coarser measurement)
  std::size_t lost_claim = 0;  // pixels whose surfel went to a lower pixel id: they change nothing
};
FuseReference surfel_fuse_cpu(std::span<const Surfel> surfels, std::span<const glm::vec4> vertices,
                              std::span<const glm::vec4> normals, std::span<const std::uint32_t> rgba,
                              ImageSize size, glm::vec4 intrinsics, const glm::mat4& camera_to_world,
                              std::uint32_t frame, const SurfelMapConfig& config);

// CPU reference of record_cleanup for tests: the ids of the surfels that survive at `frame`, in
// source order (the kernel compacts them into slots in no defined order).
std::vector<std::uint32_t> surfel_cleanup_cpu(std::span<const Surfel> surfels, std::uint32_t frame,
                                              const SurfelMapConfig& config);

}  // namespace semap::slam
