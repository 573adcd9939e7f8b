// Push constants of the Low-Res Net layer kernels (shaders/cnn/*.comp), declared once for GLSL
// and C++ (engine/cnn/cnn_params.hpp mirrors them with std430 size checks), and the input
// normalisation the network expects, shared by the preprocessing kernel and its CPU reference.
// Activations are NCHW float32 with batch 1: element (c, y, x) of a C×H×W tensor is at
// (c·H + y)·W + x.
#ifndef SEMAP_COMMON_CNN_PARAMS_GLSL
#define SEMAP_COMMON_CNN_PARAMS_GLSL
#include "common/shared.glsl"

struct ConvParams {  // cnn/conv2d and cnn/conv_transpose
  uint in_c;
  uint in_h;
  uint in_w;
  uint pad;        // symmetric zero padding (conv) or cropping (transposed conv)
  uint out_c;
  uint out_h;
  uint out_w;
  uint oc_blocks;  // ceil(out_c / channels per invocation)
};

struct ConvBlockParams {  // cnn/conv2d_uniform, cnn/conv_transpose_uniform: blocks of output channels
  ConvParams conv;
  uint block;       // the dispatch's first output-channel block (workgroup row y: block + y)
  uint block_vecs;  // vec4s from one block's weights to the next in the bound range (cnn/conv2d_uniform)
  uint pad1;
  uint pad2;
};

struct PoolParams {  // cnn/max_pool
  uint c;
  uint in_h;
  uint in_w;
  uint pad;
  uint out_h;
  uint out_w;
  uint kernel;
  uint stride;
};

struct EltwiseParams {  // cnn/eltwise: out = a (+ b) (then ReLU)
  uint count;
  uint add;   // 1: a + b, 0: a alone
  uint relu;  // 1: max(., 0)
  uint pad0;
};

struct PlaneParams {  // cnn/softmax, cnn/argmax, cnn/preprocess: per-pixel work over channels
  vec4 mean;     // preprocess: per-channel mean of RGB/255 (w unused)
  vec4 inv_std;  // preprocess: 1 / per-channel standard deviation
  uint c;
  uint h;
  uint w;
  uint pad0;
};

// The network's input convention (the contract with tools/train): RGB in 0..255, divided by
// 255, minus the ImageNet mean, over the ImageNet standard deviation, channel-planar.
SEMAP_FN vec3 imagenet_mean() { return vec3(0.485f, 0.456f, 0.406f); }
SEMAP_FN vec3 imagenet_std() { return vec3(0.229f, 0.224f, 0.225f); }
SEMAP_FN float normalize_channel(uint value, float mean, float inv_std) {
  return (float(value) / 255.0f - mean) * inv_std;
}

#endif
