// Push constants of the tracking and surfel kernels, declared once for GLSL and C++ (std430:
// mat4 and vec4 members first, then scalars in groups of four; the host static_asserts sizes
// and offsets in engine/slam/slam_params.hpp).
#ifndef SEMAP_COMMON_SLAM_PARAMS_GLSL
#define SEMAP_COMMON_SLAM_PARAMS_GLSL
#include "common/shared.glsl"

struct BilateralParams {  // slam/bilateral
  uint width;
  uint height;
  int radius;          // window half-size in pixels
  float inv_2ss;       // 1 / (2 σ_space²), σ_space in pixels
  float inv_2sd;       // 1 / (2 σ_depth²), σ_depth in metres
  float max_diff;      // neighbours farther than this in depth are left out (3 σ_depth)
  uint pad0;
  uint pad1;
};

struct IntensityParams {  // slam/intensity, slam/intensity_gradient
  uint in_width;
  uint in_height;
  uint out_width;
  uint out_height;
  uint stride;  // intensity: block size (2^level) averaged per output pixel
  uint pad0;
  uint pad1;
  uint pad2;
};

struct IcpParams {  // slam/icp_reduce: one Gauss-Newton iteration at one pyramid level
  mat4 frame_to_model;   // current estimate: frame camera -> model (rendering) camera
  // Robust weights (common/tracking.glsl robust_weight): x = ν of the ICP term's Student-t weight
  // (0: Huber with threshold `huber`, else `huber` is the t scale σ), y = the photometric
  // residuals' scale (Huber threshold, or t scale; 0: icp_reduce's PHOTO_HUBER), z = ν of the
  // photometric term (0: Huber), w = 0.
  vec4 robust;
  vec4 model_intrinsics; // model maps (full resolution)
  uint width;            // frame level size
  uint height;
  uint model_width;
  uint model_height;
  float max_dist;        // association: |p - v_m| below this (metres)
  float min_normal_cos;  // association: n·n_m above this
  float huber;           // Huber threshold (or Student-t scale) of the point-to-plane residual (metres)
  float rgb_weight;      // relative weight λ of the photometric term (0 disables it)
};

// slam/icp_reduce's rolling-shutter input (binding 10, read with ROLLING_SHUTTER): the camera's
// twist over one readout in the frame camera, ω (rad) and v (m), and where in the readout the
// frame's pose lies (omega.w: 0 first row, 0.5 middle, 1 last row).
struct IcpMotion {
  vec4 omega;     // xyz = ω · readout, w = the reference row fraction
  vec4 velocity;  // xyz = v · readout, w = 0
};

struct SurfelRenderParams {  // slam/surfel_splat, slam/surfel_resolve
  mat4 world_to_camera;
  vec4 intrinsics;   // of the target image (already scaled for the 4× index map)
  uint width;        // target image
  uint height;
  uint capacity;
  uint count_slot;   // which counter holds the live surfel count
  float min_conf;    // surfels below this confidence are not drawn
  float near_m;
  float far_m;
  uint mode;         // splat: 0 depth pass, 1 index pass; resolve_packed: 1 index and depth only
  float max_footprint;  // splat: largest disc radius in pixels (0: one pixel)
  float blend_rel;      // > 0: blended vertices and normals, window blend_rel · depth (common/surfel_blend.glsl)
  float second_min_conf;   // splat64: the second target's confidence threshold ...
  float second_footprint;  // ... and disc cap (0: one pixel); < 0: no second target
};

struct SurfelFuseParams {  // slam/surfel_fuse
  mat4 camera_to_world;
  vec4 intrinsics;        // input frame
  uint width;             // input frame
  uint height;
  uint capacity;
  uint count_slot;
  float frame;            // time stamp written into touched surfels (frame number)
  float max_depth_diff;   // association: along-ray distance below this (metres) ...
  float depth_diff_rel;   // ... plus this fraction of the depth
  float min_normal_cos;   // association: normals within ~20°
  uint mode;              // 0: associate and claim, 1: merge or append
  uint index_scale;       // index map resolution factor (4)
  float sigma;            // confidence α = exp(-γ²/2σ²)
  float coarsen_ratio;    // merges whose radius exceeds this × the surfel's only add confidence
};

struct SurfelCleanupParams {  // slam/surfel_cleanup
  uint capacity;
  uint src_slot;
  uint dst_slot;
  uint frame;
  float stable_conf;  // c_stable
  uint max_unseen;    // t_max: unstable surfels unseen this many frames are removed
  uint dispatched;    // invocations covering the source (host bound on its count): remap entries written
  uint pad1;
};

#endif
