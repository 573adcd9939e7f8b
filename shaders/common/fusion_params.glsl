// Push constants of the segment-wise probability fusion (semantic/*), declared once for GLSL
// and C++ (engine/semantic/fusion_params.hpp checks the layout).
#ifndef SEMAP_COMMON_FUSION_PARAMS_GLSL
#define SEMAP_COMMON_FUSION_PARAMS_GLSL
#include "common/shared.glsl"

// Block sums are accumulated in fixed point with integer atomics (deterministic and
// portable, unlike float atomics): value · FUSION_SCALE, rounded.
#define FUSION_SCALE 65536.0f

struct BlockFusionParams {  // semantic/block_fusion
  uint width;        // rendered label map L (W × H)
  uint height;
  uint cells_x;      // CNN output S̃ (W/8 × H/8), one workgroup per cell
  uint cells_y;
  uint classes;      // N
  uint label_capacity;
  uint pad0;
  uint pad1;
};

struct LabelUpdateParams {  // semantic/label_update
  uint label_count;  // labels 0..label_count-1 are updated
  uint classes;
  uint pad0;
  uint pad1;
};

struct SurfelCompactParams {  // semantic/surfel_compact
  uint remap_count;  // entries of the map's remap (the surfels before its compaction)
  uint classes;
  uint pad0;
  uint pad1;
};

struct SurfelClassMapParams {  // semantic/surfel_class_map
  uint width;
  uint height;
  uint classes;
  uint surfel_capacity;  // slots of the per-surfel probabilities
};

struct LabelRenderParams {  // semantic/label_map, semantic/class_map
  uint width;
  uint height;
  uint classes;
  uint label_capacity;
};

struct SurfelFusionParams {  // semantic/surfel_fusion (the per-surfel baseline)
  mat4 world_to_camera;
  vec4 intrinsics;     // of the index image and the label map (W × H)
  uint width;
  uint height;
  uint cells_x;        // CNN output resolution
  uint cells_y;
  uint classes;
  uint surfel_count;
  uint cell;           // W / cells_x
  uint pad0;
  float depth_tol_abs;  // visibility: within depth_tol_abs + depth_tol_rel · z of the rendered depth
  float depth_tol_rel;
  uint pad1;
  uint pad2;
};

#endif
