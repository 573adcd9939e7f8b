#include "cnn/winograd.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace semap::cnn {

namespace {

constexpr std::uint32_t kChannels = 8;  // output channels per chunk and per invocation of the products
constexpr std::uint32_t kRanges = 8;    // weight ranges (uniform bindings) per dispatch (RANGES in the shader)
constexpr std::uint32_t kSlots = 6;     // positions per dispatch of cnn/winograd_gemm_uniform (SLOTS there)

std::uint32_t tile_side(std::uint32_t m) { return m + 2; }

// G (T×3) of F(m×m, 3×3), exact fractions, row-major.
const double* winograd_g(std::uint32_t m) {
  static const double g2[12] = {1, 0, 0, 0.5, 0.5, 0.5, 0.5, -0.5, 0.5, 0, 0, 1};
  static const double g4[18] = {1.0 / 4,  0,         0,         -1.0 / 6, -1.0 / 6, -1.0 / 6,
                                -1.0 / 6, 1.0 / 6,   -1.0 / 6,  1.0 / 24, 1.0 / 12, 1.0 / 6,
                                1.0 / 24, -1.0 / 12, 1.0 / 6,   0,        0,        1};
  return m == 4 ? g4 : g2;
}

void check_m(std::uint32_t m) {
  if (m != 2 && m != 4) throw std::invalid_argument("cnn/winograd: tile outputs m must be 2 or 4, not " + std::to_string(m));
}

// Non-zero entries of Bᵀ and Aᵀ: the multiply-adds a transform does once zeros fold away.
double nonzeros(float (*entry)(std::uint32_t, std::uint32_t, std::uint32_t), std::uint32_t m, std::uint32_t rows) {
  double n = 0;
  for (std::uint32_t i = 0; i < rows; ++i)
    for (std::uint32_t j = 0; j < tile_side(m); ++j) n += entry(m, i, j) != 0.0f;
  return n;
}
float bt(std::uint32_t m, std::uint32_t i, std::uint32_t j) { return shader::winograd_bt(m, i, j); }
float at(std::uint32_t m, std::uint32_t i, std::uint32_t j) { return shader::winograd_at(m, i, j); }

std::size_t align_up(std::size_t v, std::size_t a) { return (v + a - 1) / a * a; }

gpu::SpecConstants output_constants(bool texels, std::uint32_t m, bool relu, bool residual) {
  const auto set = [&](const auto& k) {
    return gpu::SpecConstants().set(k.M, m).set(k.RELU, relu ? 1u : 0u).set(k.RESIDUAL, residual ? 1u : 0u);
  };
  return texels ? set(kernels::cnn_winograd_output_texels) : set(kernels::cnn_winograd_output);
}

}  // namespace

bool winograd_applies(const Layer& l) {
  return l.op == LayerOp::conv && l.kernel == 3 && l.stride == 1 && l.pad <= 2;
}

std::vector<float> winograd_filters(std::span<const float> w, std::uint32_t out_c, std::uint32_t in_c,
                                    std::uint32_t m) {
  check_m(m);
  if (w.size() != std::size_t{out_c} * in_c * 9) throw std::invalid_argument("cnn/winograd: weight count does not match 3×3");
  const std::uint32_t t = tile_side(m);
  const double* g = winograd_g(m);
  std::vector<float> u(std::size_t{t} * t * out_c * in_c);
  for (std::uint32_t o = 0; o < out_c; ++o)
    for (std::uint32_t c = 0; c < in_c; ++c) {
      const float* f = &w[(std::size_t{o} * in_c + c) * 9];
      for (std::uint32_t i = 0; i < t; ++i)
        for (std::uint32_t j = 0; j < t; ++j) {
          double s = 0;
          for (std::uint32_t a = 0; a < 3; ++a)
            for (std::uint32_t b = 0; b < 3; ++b) s += g[i * 3 + a] * double(f[a * 3 + b]) * g[j * 3 + b];
          u[((std::size_t{i} * t + j) * out_c + o) * in_c + c] = float(s);
        }
    }
  return u;
}

std::vector<float> winograd_conv_cpu(std::span<const float> in, TensorShape is, const Layer& l, TensorShape os,
                                     std::uint32_t m, std::span<const float> residual) {
  check_m(m);
  if (!winograd_applies(l)) throw std::invalid_argument("cnn/winograd: layer '" + l.name + "' is not 3×3 stride 1");
  const std::uint32_t t = tile_side(m), tt = t * t;
  const std::uint32_t tiles_x = div_up(os.w, m), tiles_y = div_up(os.h, m), tiles = tiles_x * tiles_y;
  const auto u = winograd_filters(l.weights, os.c, is.c, m);
  // V[ξ][c][tile], as cnn/winograd_input writes it.
  std::vector<float> v(std::size_t{tt} * is.c * tiles);
  for (std::uint32_t c = 0; c < is.c; ++c)
    for (std::uint32_t n = 0; n < tiles; ++n) {
      const int y0 = int(n / tiles_x * m) - int(l.pad), x0 = int(n % tiles_x * m) - int(l.pad);
      float d[6][6] = {}, e[6][6];
      for (std::uint32_t i = 0; i < t; ++i)
        for (std::uint32_t j = 0; j < t; ++j) {
          const int y = y0 + int(i), x = x0 + int(j);
          if (y >= 0 && y < int(is.h) && x >= 0 && x < int(is.w)) d[i][j] = in[(std::size_t{c} * is.h + y) * is.w + x];
        }
      for (std::uint32_t i = 0; i < t; ++i)
        for (std::uint32_t j = 0; j < t; ++j) {
          float s = 0.0f;
          for (std::uint32_t k = 0; k < t; ++k) s += bt(m, i, k) * d[k][j];
          e[i][j] = s;
        }
      for (std::uint32_t i = 0; i < t; ++i)
        for (std::uint32_t j = 0; j < t; ++j) {
          float s = 0.0f;
          for (std::uint32_t k = 0; k < t; ++k) s += e[i][k] * bt(m, j, k);
          v[(std::size_t{i * t + j} * is.c + c) * tiles + n] = s;
        }
    }
  std::vector<float> out(os.count());
  std::vector<float> prod(tt);
  for (std::uint32_t o = 0; o < os.c; ++o)
    for (std::uint32_t n = 0; n < tiles; ++n) {
      for (std::uint32_t x = 0; x < tt; ++x) {
        float s = 0.0f;  // cnn/winograd_gemm: the sum over input channels in channel order
        for (std::uint32_t c = 0; c < is.c; ++c)
          s += v[(std::size_t{x} * is.c + c) * tiles + n] * u[(std::size_t{x} * os.c + o) * is.c + c];
        prod[x] = s;
      }
      float e[4][6];
      for (std::uint32_t i = 0; i < m; ++i)
        for (std::uint32_t j = 0; j < t; ++j) {
          float s = 0.0f;
          for (std::uint32_t k = 0; k < t; ++k) s += at(m, i, k) * prod[k * t + j];
          e[i][j] = s;
        }
      const std::uint32_t ty = n / tiles_x, tx = n % tiles_x;
      for (std::uint32_t i = 0; i < m; ++i)
        for (std::uint32_t j = 0; j < m; ++j) {
          const std::uint32_t oy = ty * m + i, ox = tx * m + j;
          if (oy >= os.h || ox >= os.w) continue;
          float s = 0.0f;
          for (std::uint32_t k = 0; k < t; ++k) s += e[i][k] * at(m, j, k);
          const std::size_t idx = (std::size_t{o} * os.h + oy) * os.w + ox;
          float y = s + l.bias[o];
          if (!residual.empty()) y += residual[idx];
          out[idx] = l.relu ? std::max(y, 0.0f) : y;
        }
    }
  return out;
}

WinogradConv::Plan WinogradConv::plan(const gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out,
                                      WinogradBlocking blocking) {
  check_m(blocking.m);
  if (blocking.tiles != 4 && blocking.tiles != 8 && blocking.tiles != 16)
    throw std::invalid_argument("cnn/winograd: tiles per invocation must be 4, 8 or 16");
  if (!winograd_applies(layer))
    throw std::invalid_argument("cnn/winograd: layer '" + layer.name + "' is not a 3×3 stride-1 convolution (kernel " +
                                std::to_string(layer.kernel) + ", stride " + std::to_string(layer.stride) + ", pad " +
                                std::to_string(layer.pad) + ")");
  if (out.h != in.h + 2 * layer.pad - 2 || out.w != in.w + 2 * layer.pad - 2)
    throw std::invalid_argument("cnn/winograd: layer '" + layer.name + "': output shape does not match 3×3 stride 1");
  Plan pl;
  const std::uint32_t m = blocking.m, t = tile_side(m), tt = t * t;
  const std::uint32_t tiles_x = div_up(out.w, m), tiles = tiles_x * div_up(out.h, m);
  const std::uint32_t tiles_pad = div_up(tiles, blocking.tiles) * blocking.tiles;
  const std::uint32_t oc_blocks = div_up(out.c, kChannels);
  const std::uint32_t chunk_vecs = static_cast<std::uint32_t>(uniform_stride(ctx, in.c * 2) / 16);
  pl.chunk_bytes = std::size_t{chunk_vecs} * 16;
  const std::size_t range = ctx.limits().maxUniformBufferRange;
  if (pl.chunk_bytes > range)
    throw std::invalid_argument("cnn/winograd: layer '" + layer.name + "' has " + std::to_string(in.c) +
                                " input channels; one chunk's weights exceed maxUniformBufferRange");
  const std::uint32_t chunks = tt * oc_blocks;
  pl.chunks_per_range = std::min<std::uint32_t>(chunks, static_cast<std::uint32_t>(range / pl.chunk_bytes));
  pl.chunks_per_dispatch = std::min(chunks, pl.chunks_per_range * kRanges);
  pl.gemm_dispatches = div_up(chunks, pl.chunks_per_dispatch);
  // The uniform-tiles variant: one position's tiles and its weights each fit a uniform range,
  // chunks packed without padding and every range offset aligned (with an aligned scratch view).
  const std::size_t ubo_align = std::max<std::size_t>(16, ctx.limits().minUniformBufferOffsetAlignment);
  const std::size_t slice = std::size_t{in.c} * tiles_pad * 4;
  pl.uniform_tiles = blocking.uniform_tiles && pl.chunk_bytes == std::size_t{in.c} * 32 &&
                     std::size_t{oc_blocks} * pl.chunk_bytes <= range && slice <= range && slice % ubo_align == 0 &&
                     ctx.limits().maxPerStageDescriptorUniformBuffers >= 2 * kSlots;
  if (pl.uniform_tiles) pl.gemm_dispatches = div_up(tt, kSlots);
  // The same packing read through two texel views (every position's weights, every position's
  // tiles): one dispatch.
  const std::size_t texel_align = std::max<std::size_t>(16, ctx.limits().minTexelBufferOffsetAlignment);
  pl.gemm_texels = pl.uniform_tiles && blocking.texels && texels_fit(ctx, std::size_t{tt} * oc_blocks * pl.chunk_bytes) &&
                   texels_fit(ctx, std::size_t{tt} * slice);
  if (pl.gemm_texels) pl.gemm_dispatches = 1;
  pl.uniform_align = std::max(ubo_align, pl.gemm_texels ? texel_align : std::size_t{16});
  // Workgroups of the products: one row of tile blocks of one chunk, fitted (whole subgroups).
  const std::size_t tile_blocks = tiles_pad / blocking.tiles;
  pl.gemm_workgroup = fitted_workgroup(ctx, tile_blocks);
  if (pl.uniform_tiles) {
    // Or x over (output block, tile block) pairs, where that leaves fewer lanes idle (the layers
    // with few tiles: 5 blocks of tiles in 8-lane groups ran 62 % full).
    const std::size_t rows_lanes = std::size_t{oc_blocks} * div_up(tile_blocks, pl.gemm_workgroup) * pl.gemm_workgroup;
    const std::uint32_t flat_wg = fitted_workgroup(ctx, tile_blocks * oc_blocks);
    if (std::size_t{div_up(tile_blocks * oc_blocks, flat_wg)} * flat_wg < rows_lanes) {
      pl.gemm_flat = true;
      pl.gemm_workgroup = flat_wg;
    }
  }
  pl.input_workgroup = fitted_workgroup(ctx, std::size_t{tiles_pad} * in.c);
  pl.output_workgroup = fitted_workgroup(ctx, std::size_t{tiles} * out.c);
  pl.input_groups = flat_groups(ctx, std::size_t{tiles_pad} * in.c, pl.input_workgroup);
  pl.output_groups = flat_groups(ctx, std::size_t{tiles} * out.c, pl.output_workgroup);
  pl.params = {in.c, in.h, in.w, layer.pad, out.c, out.h, out.w, tiles_x, tiles, tiles_pad,
               oc_blocks * kChannels, oc_blocks, 0u, chunk_vecs, 0u, 0u};
  pl.tiles_bytes = std::size_t{tt} * in.c * tiles_pad * 4;
  pl.products_offset =
      align_up(pl.tiles_bytes, std::max<std::size_t>({64, ctx.limits().minStorageBufferOffsetAlignment,
                                                      ctx.limits().minTexelBufferOffsetAlignment}));
  pl.products_bytes = std::size_t{tt} * pl.params.out_cp * tiles_pad * 4;
  pl.input_texels = blocking.texels && texels_fit(ctx, in.count() * 4);
  pl.output_texels = blocking.texels && texels_fit(ctx, pl.products_bytes) && texels_fit(ctx, out.count() * 4);
  return pl;
}

WinogradConv::WinogradConv(gpu::Context& ctx, const Layer& layer, TensorShape in, TensorShape out,
                           WinogradBlocking blocking)
    : blocking_(blocking),
      residual_(layer.inputs.size() == 2),
      plan_(plan(ctx, layer, in, out, blocking)),
      input_(ctx,
             plan_.input_texels ? gpu::KernelId(kernels::cnn_winograd_input_texels)
                                : gpu::KernelId(kernels::cnn_winograd_input),
             {plan_.input_workgroup, 1, 1},
             plan_.input_texels ? gpu::SpecConstants().set(kernels::cnn_winograd_input_texels.M, blocking.m)
                                : gpu::SpecConstants().set(kernels::cnn_winograd_input.M, blocking.m)),
      gemm_(ctx,
            plan_.gemm_texels     ? gpu::KernelId(kernels::cnn_winograd_gemm_uniform_texels)
            : plan_.uniform_tiles ? gpu::KernelId(kernels::cnn_winograd_gemm_uniform)
                                  : gpu::KernelId(kernels::cnn_winograd_gemm),
            {plan_.gemm_workgroup, 1, 1},
            plan_.gemm_texels
                ? gpu::SpecConstants()
                      .set(kernels::cnn_winograd_gemm_uniform_texels.PX, blocking.tiles)
                      .set(kernels::cnn_winograd_gemm_uniform_texels.FLAT, plan_.gemm_flat ? 1u : 0u)
            : plan_.uniform_tiles
                ? gpu::SpecConstants()
                      .set(kernels::cnn_winograd_gemm_uniform.PX, blocking.tiles)
                      .set(kernels::cnn_winograd_gemm_uniform.WEIGHT_VECS, plan_.params.oc_blocks * plan_.params.chunk_vecs)
                      .set(kernels::cnn_winograd_gemm_uniform.TILE_VECS, in.c * plan_.params.tiles_pad / 4)
                      .set(kernels::cnn_winograd_gemm_uniform.FLAT, plan_.gemm_flat ? 1u : 0u)
                : gpu::SpecConstants()
                      .set(kernels::cnn_winograd_gemm.PX, blocking.tiles)
                      .set(kernels::cnn_winograd_gemm.WEIGHT_VECS, plan_.chunks_per_range * plan_.params.chunk_vecs)
                      .set(kernels::cnn_winograd_gemm.CHUNKS_PER_RANGE, plan_.chunks_per_range)),
      output_(ctx,
              plan_.output_texels ? gpu::KernelId(kernels::cnn_winograd_output_texels)
                                  : gpu::KernelId(kernels::cnn_winograd_output),
              {plan_.output_workgroup, 1, 1}, output_constants(plan_.output_texels, blocking.m, layer.relu, residual_)) {
  // Weights: chunk (ξ, block) holds [input channel][8 output channels], every chunk at an aligned
  // offset, zero chunks after the last so that every binding is a whole range.
  const std::uint32_t tt = tile_side(blocking.m) * tile_side(blocking.m);
  const std::uint32_t oc_blocks = plan_.params.oc_blocks, chunk_vecs = plan_.params.chunk_vecs;
  const auto u = winograd_filters(layer.weights, out.c, in.c, blocking.m);
  const std::size_t ranges = div_up(std::size_t{tt} * oc_blocks, plan_.chunks_per_range);
  std::vector<float> packed(ranges * plan_.chunks_per_range * chunk_vecs * 4, 0.0f);
  for (std::uint32_t x = 0; x < tt; ++x)
    for (std::uint32_t o = 0; o < out.c; ++o)
      for (std::uint32_t c = 0; c < in.c; ++c) {
        const std::size_t chunk = std::size_t{x} * oc_blocks + o / kChannels;
        packed[chunk * chunk_vecs * 4 + std::size_t{c} * kChannels + o % kChannels] =
            u[(std::size_t{x} * out.c + o) * in.c + c];
      }
  weights_ = upload_floats(ctx, packed, layer.name + " winograd weights");
  bias_ = upload_floats(ctx, pack_bias(layer.bias, kChannels), layer.name + " bias");
}

void WinogradConv::record(gpu::CommandStream& s, TensorView in, TensorView out, TensorView residual,
                          TensorView scratch) const {
  const auto& p = plan_.params;
  const std::size_t in_count = std::size_t{p.in_c} * p.in_h * p.in_w;
  const std::size_t out_count = std::size_t{p.out_c} * p.out_h * p.out_w;
  check_view(in, in_count, "winograd input");
  check_view(out, out_count, "winograd output");
  if (residual_) check_view(residual, out_count, "winograd residual");
  check_view(scratch, scratch_bytes() / 4, "winograd scratch");
  if (plan_.uniform_tiles && scratch.offset % plan_.uniform_align)
    throw std::invalid_argument("cnn/winograd: scratch view offset " + std::to_string(scratch.offset) +
                                " is not a multiple of the uniform-buffer (and texel) offset alignment " +
                                std::to_string(plan_.uniform_align));
  const std::uint32_t m = blocking_.m, t = tile_side(m), tt = t * t;
  gpu::Buffer& sb = *scratch.buffer;
  const gpu::BufferUse tiles_w = gpu::writes(sb, scratch.offset, plan_.tiles_bytes);
  const gpu::BufferUse tiles_r = gpu::reads(sb, scratch.offset, plan_.tiles_bytes);
  const gpu::BufferUse prods_w = gpu::writes(sb, scratch.offset + plan_.products_offset, plan_.products_bytes);
  const gpu::BufferUse prods_r = gpu::reads(sb, scratch.offset + plan_.products_offset, plan_.products_bytes);

  // 1. Input transform: the input once, V written; 2·T·nnz(Bᵀ) multiply-adds per tile and channel.
  s.annotate({.read_bytes = double(in_count) * 4,
              .written_bytes = double(plan_.tiles_bytes),
              .flops = 4.0 * t * nonzeros(bt, m, t) * p.tiles * p.in_c,
              .flops_known = true});
  s.dispatch(input_, {read_floats(in, plan_.input_texels), tiles_w}, p, plan_.input_groups);

  // 2. The products.
  const std::uint32_t chunks = tt * p.oc_blocks;
  const double row_bytes = double(p.in_c) * p.tiles_pad * 4;  // V of one position
  const std::uint32_t tile_blocks = p.tiles_pad / blocking_.tiles;
  const auto gemm_groups = [&](std::uint32_t positions) {
    const std::uint32_t wg = gemm_.workgroup().x;
    return plan_.gemm_flat ? std::array<std::uint32_t, 3>{div_up(std::size_t{tile_blocks} * p.oc_blocks, wg), positions, 1}
                           : std::array<std::uint32_t, 3>{div_up(tile_blocks, wg), positions * p.oc_blocks, 1};
  };
  if (plan_.gemm_texels) {
    // Every position in one dispatch: the weights and the tiles of all of them as two texel views.
    const std::size_t weights = std::size_t{tt} * p.oc_blocks * plan_.chunk_bytes;
    s.annotate({.read_bytes = tt * row_bytes + double(weights),
                .written_bytes = double(tt) * p.out_cp * p.tiles_pad * 4,
                .flops = 2.0 * tt * p.out_cp * p.in_c * p.tiles_pad,
                .flops_known = true});
    const gpu::BufferUse uses[] = {gpu::reads_texels(weights_, VK_FORMAT_R32G32B32A32_SFLOAT, 0, weights),
                                   gpu::reads_texels(sb, VK_FORMAT_R32G32B32A32_SFLOAT, scratch.offset, plan_.tiles_bytes),
                                   prods_w};
    s.dispatch(gemm_, uses, &p, sizeof(p), gemm_groups(tt));
  } else if (plan_.uniform_tiles) {
    // kSlots positions per dispatch, each its weights and its tiles as two uniform ranges
    // (slots past the last position repeat it; the shader does not read them).
    const std::size_t slice = std::size_t{p.in_c} * p.tiles_pad * 4;
    const std::size_t weights = std::size_t{p.oc_blocks} * plan_.chunk_bytes;
    for (std::uint32_t d = 0; d < plan_.gemm_dispatches; ++d) {
      shader::WinogradParams q = p;
      q.chunk_base = d * kSlots;
      const std::uint32_t n = std::min(kSlots, tt - q.chunk_base);
      s.annotate({.read_bytes = n * (row_bytes + double(weights)),
                  .written_bytes = double(n) * p.out_cp * p.tiles_pad * 4,
                  .flops = 2.0 * n * p.out_cp * p.in_c * p.tiles_pad,
                  .flops_known = true});
      std::array<gpu::BufferUse, 2 * kSlots + 1> uses;
      for (std::uint32_t r = 0; r < kSlots; ++r) {
        const std::size_t pos = std::min(q.chunk_base + r, tt - 1);
        uses[r] = gpu::reads(weights_, pos * weights, weights);
        uses[kSlots + r] = gpu::reads(sb, scratch.offset + pos * slice, slice);
      }
      uses[2 * kSlots] = prods_w;
      s.dispatch(gemm_, uses, &q, sizeof(q), gemm_groups(n));
    }
  } else {
    // chunks_per_dispatch chunks per dispatch, in up to kRanges uniform ranges of weights
    // (bindings past the last range repeat it; the shader does not read them).
    const std::size_t range = std::size_t{plan_.chunks_per_range} * plan_.chunk_bytes;
    const std::size_t last_range = div_up(chunks, plan_.chunks_per_range) - 1;
    for (std::uint32_t d = 0; d < plan_.gemm_dispatches; ++d) {
      shader::WinogradParams q = p;
      q.chunk_base = d * plan_.chunks_per_dispatch;
      const std::uint32_t n = std::min(plan_.chunks_per_dispatch, chunks - q.chunk_base);
      const std::uint32_t positions = (q.chunk_base + n - 1) / p.oc_blocks - q.chunk_base / p.oc_blocks + 1;
      s.annotate({.read_bytes = positions * row_bytes + double(n) * p.in_c * kChannels * 4,
                  .written_bytes = double(n) * kChannels * p.tiles_pad * 4,
                  .flops = 2.0 * n * kChannels * p.in_c * p.tiles_pad,
                  .flops_known = true});
      std::array<gpu::BufferUse, kRanges + 2> uses;
      uses[0] = tiles_r;
      for (std::uint32_t r = 0; r < kRanges; ++r) {
        const std::size_t index = std::min<std::size_t>(std::size_t{q.chunk_base / plan_.chunks_per_range} + r, last_range);
        uses[1 + r] = gpu::reads(weights_, index * range, range);
      }
      uses[kRanges + 1] = prods_w;
      s.dispatch(gemm_, uses, &q, sizeof(q), {div_up(p.tiles_pad / blocking_.tiles, gemm_.workgroup().x), n, 1});
    }
  }

  // 3. Output transform with bias, residual and ReLU: M of the real tiles once, the output written.
  // Without a residual its binding is one float of the input, bound but unread.
  s.annotate({.read_bytes = double(tt) * p.out_c * p.tiles * 4 + (residual_ ? double(out_count) * 4 : 0),
              .written_bytes = double(out_count) * 4,
              .flops = 2.0 * (t + m) * nonzeros(at, m, m) * p.tiles * p.out_c,
              .flops_known = true});
  const bool tex = plan_.output_texels;
  const gpu::BufferUse uses[] = {
      tex ? gpu::reads_texels(sb, VK_FORMAT_R32_SFLOAT, scratch.offset + plan_.products_offset, plan_.products_bytes)
          : prods_r,
      gpu::reads(bias_),
      read_floats(residual_ ? TensorView{residual.buffer, residual.offset, out_count * 4}
                            : TensorView{in.buffer, in.offset, 4},
                  tex),
      out.write()};
  s.dispatch(output_, uses, &p, sizeof(p), plan_.output_groups);
}

}  // namespace semap::cnn
