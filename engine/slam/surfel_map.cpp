#include "slam/surfel_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

namespace semap::shader {
#include "common/camera.glsl"
#include "common/surfel_blend.glsl"
#include "common/surfel_footprint.glsl"
#include "common/surfel_fuse.glsl"
}

namespace semap::slam {
namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;
// slam/surfel_resolve_packed and slam/surfel_fuse read the 64-bit words of slam/surfel_splat64
// (id, depth bits) and slam/surfel_associate64 (grid pixel, distance bits) as pairs of 32-bit
// words: the device stores them as the host does, little-endian.
static_assert(std::endian::native == std::endian::little, "the packed splat words assume little-endian memory");

// The association grid's intrinsics: the frame's at `scale` times the resolution (pixel centres kept).
glm::vec4 index_intrinsics(glm::vec4 k, std::uint32_t scale) {
  return {k.x * scale, k.y * scale, (k.z + 0.5f) * scale - 0.5f, (k.w + 0.5f) * scale - 0.5f};
}

bool one_pass(const gpu::Context& ctx, const SurfelMapConfig& c) { return c.int64_atomics && ctx.info().int64_atomics; }


// slam/surfel_fuse's parameters, for the kernel (mode set per pass) and its CPU reference.
shader::SurfelFuseParams fuse_params(const SurfelMapConfig& c, const glm::mat4& camera_to_world, glm::vec4 k,
                                     ImageSize size, std::uint32_t count_slot, std::uint32_t frame) {
  return {.camera_to_world = camera_to_world,
          .intrinsics = k,
          .width = size.width,
          .height = size.height,
          .capacity = c.capacity,
          .count_slot = count_slot,
          .frame = float(frame),
          .max_depth_diff = c.max_depth_diff_m,
          .depth_diff_rel = c.depth_diff_rel,
          .min_normal_cos = c.min_normal_cos,
          .mode = 0u,
          .index_scale = c.index_scale,
          .sigma = c.sigma,
          .coarsen_ratio = c.coarsen_ratio};
}
// slam/surfel_associate's parameters (mode set per pass without 64-bit atomics), for the kernel
// and its CPU reference.
shader::SurfelAssociateParams associate_params(const SurfelMapConfig& c, const glm::mat4& camera_to_world, glm::vec4 k,
                                               ImageSize size, std::uint32_t count_slot) {
  return {.world_to_camera = glm::inverse(camera_to_world),
          .index_intrinsics = index_intrinsics(k, c.index_scale),
          .width = size.width,
          .height = size.height,
          .index_scale = c.index_scale,
          .capacity = c.capacity,
          .count_slot = count_slot,
          .near_m = c.near_m,
          .far_m = c.far_m,
          .max_depth_diff = c.max_depth_diff_m,
          .depth_diff_rel = c.depth_diff_rel,
          .min_normal_cos = c.min_normal_cos,
          .mode = 0u,
          .pad0 = 0u};
}
constexpr std::uint32_t kRefused = 2, kRemoved = 3;
constexpr std::uint32_t kFrontPass = 2;  // slam/surfel_associate's mode: each grid pixel's least depth
constexpr VkFormat kRows = VK_FORMAT_R32G32B32A32_SFLOAT, kWords = VK_FORMAT_R32_UINT, kPairs = VK_FORMAT_R32G32_UINT;

// Whether the map's kernels read the surfels through texel views (the _texels variants): asked
// for, and the whole map's rows fit one view on this device.
bool surfel_texels(const gpu::Context& ctx, const SurfelMapConfig& c) {
  return c.texel_reads && gpu::texels_fit(ctx, kRows, std::size_t{std::max(1u, c.capacity)} * sizeof(Surfel));
}

// Words per frame pixel of the association: packed (grid pixel, distance) with 64-bit atomics,
// else the grid pixel.
std::uint32_t association_stride(const gpu::Context& ctx, const SurfelMapConfig& c) { return one_pass(ctx, c) ? 2u : 1u; }

// Whether slam/surfel_associate and slam/surfel_fuse read through texel views (their _texels
// variants): the surfels, and the frame's maps, the association and the claims fit views as well.
bool fuse_texels(const gpu::Context& ctx, const SurfelMapConfig& c, ImageSize frame) {
  const std::size_t px = frame.pixels();
  return surfel_texels(ctx, c) && gpu::texels_fit(ctx, kRows, px * 16) &&
         gpu::texels_fit(ctx, kWords, px * 4 * association_stride(ctx, c)) &&
         gpu::texels_fit(ctx, kWords, px * 4 * c.index_scale * c.index_scale) &&  // the grid's depths
         gpu::texels_fit(ctx, kWords, std::size_t{std::max(1u, c.capacity)} * 4);  // the claims
}

// slam/surfel_fuse's constant, for whichever of its two variants K is.
template <typename K>
gpu::SpecConstants fuse_constants(const K& kernel, const gpu::Context& ctx, const SurfelMapConfig& c) {
  return gpu::SpecConstants().set(kernel.INDEX_STRIDE, association_stride(ctx, c));
}

// slam/surfel_associate's kernel: one pass with 64-bit atomics or two without, through texel views
// or storage buffers.
gpu::TypedKernel<shader::SurfelAssociateParams> associate_kernel(gpu::Context& ctx, const SurfelMapConfig& c,
                                                                 bool texels) {
  const auto make = [&](const auto& kernel) {
    return gpu::TypedKernel<shader::SurfelAssociateParams>(
        ctx, kernel, gpu::linear_workgroup(ctx),
        gpu::SpecConstants().set(kernel.SEARCH_MARGIN, static_cast<int>(c.search_margin)));
  };
  if (one_pass(ctx, c))
    return texels ? make(kernels::slam_surfel_associate64_texels) : make(kernels::slam_surfel_associate64);
  return texels ? make(kernels::slam_surfel_associate_texels) : make(kernels::slam_surfel_associate);
}

// The association's settings, checked before its kernels are built: a surfel offers itself
// to at most 3×3 pixels (margin ≤ scale), and the grid stays within the scales the tests cover.
const SurfelMapConfig& checked_association(const SurfelMapConfig& c) {
  if (c.index_scale == 0 || c.index_scale > 5)
    throw std::invalid_argument("slam::SurfelMap: index scale " + std::to_string(c.index_scale) + " outside [1, 5]");
  if (c.search_margin > c.index_scale)
    throw std::invalid_argument("slam::SurfelMap: search margin " + std::to_string(c.search_margin) +
                                " exceeds the index scale " + std::to_string(c.index_scale));
  return c;
}

}  // namespace

RenderTarget::RenderTarget(gpu::Context& ctx, ImageSize s, glm::vec4 k)
    : size(s),
      intrinsics(k),
      depth(ctx, s.pixels(), "render depth"),
      index(ctx, s.pixels(), "render index", gpu::MemoryUse::readback),
      vertices(ctx, s.pixels(), "render vertices", gpu::MemoryUse::readback),
      normals(ctx, s.pixels(), "render normals", gpu::MemoryUse::readback),
      colors(ctx, s.pixels(), "render colours", gpu::MemoryUse::readback),
      intensity(ctx, s.pixels(), "render intensity"),
      gradient(ctx, s.pixels(), "render gradient"),
      blend(ctx, s.pixels() * shader::blend_stride, "render blend shares"),
      packed(ctx, s.pixels(), "render packed depth and index") {}

SurfelMap::SurfelMap(gpu::Context& ctx, ImageSize frame_size, glm::vec4 intrinsics, SurfelMapConfig config)
    : ctx_(ctx),
      config_(checked_association(config)),
      frame_size_(frame_size),
      intrinsics_(intrinsics),
      fuse_texels_(fuse_texels(ctx, config_, frame_size)),
      splat_(ctx, kernels::slam_surfel_splat, gpu::linear_workgroup(ctx)),
      blend_(ctx, kernels::slam_surfel_blend, gpu::linear_workgroup(ctx)),
      resolve_(ctx, kernels::slam_surfel_resolve, gpu::image_workgroup(ctx)),
      associate_(associate_kernel(ctx, config_, fuse_texels_)),
      fuse_(ctx, fuse_texels_ ? gpu::KernelId(kernels::slam_surfel_fuse_texels) : gpu::KernelId(kernels::slam_surfel_fuse),
            gpu::image_workgroup(ctx),
            fuse_texels_ ? fuse_constants(kernels::slam_surfel_fuse_texels, ctx, config_)
                         : fuse_constants(kernels::slam_surfel_fuse, ctx, config_)),
      cleanup_(ctx,
               surfel_texels(ctx, config_) ? gpu::KernelId(kernels::slam_surfel_cleanup_texels)
                                           : gpu::KernelId(kernels::slam_surfel_cleanup),
               gpu::linear_workgroup(ctx)),
      gradient_(ctx),
      surfels_{gpu::TypedBuffer<Surfel>(ctx, std::max(1u, config.capacity), "surfels A"),
               gpu::TypedBuffer<Surfel>(ctx, std::max(1u, config.capacity), "surfels B")},
      counters_(ctx, 4, "surfel counters", gpu::MemoryUse::readback),
      claims_(ctx, std::max(1u, config.capacity), "surfel claims"),
      remap_(ctx, std::max(1u, config.capacity), "surfel remap"),
      association_(ctx, frame_size.pixels() * association_stride(ctx, config), "surfel association"),
      association_distance_(ctx, one_pass(ctx, config) ? 1 : frame_size.pixels(), "surfel association distances"),
      front_(ctx, frame_size.pixels() * config.index_scale * config.index_scale, "association grid depth"),
      grid_ids_(ctx, frame_size.pixels() * config.index_scale * config.index_scale, "association grid ids") {
  if (one_pass(ctx, config)) {
    const bool texels = surfel_texels(ctx, config_);
    splat64_.emplace(ctx, texels ? gpu::KernelId(kernels::slam_surfel_splat64_texels) : gpu::KernelId(kernels::slam_surfel_splat64),
                     gpu::linear_workgroup(ctx));
    resolve_packed_.emplace(ctx, kernels::slam_surfel_resolve_packed, gpu::image_workgroup(ctx));
    // A target too large for a view of its packed words is resolved through storage buffers.
    if (texels) resolve_packed_texels_.emplace(ctx, kernels::slam_surfel_resolve_packed_texels, gpu::image_workgroup(ctx));
    // Per surfel: the surfel and one packed word per covered pixel (a lower bound for discs).
    splat64_->set_cost({.read_bytes = sizeof(Surfel) + 8.0, .written_bytes = 8, .flops = 40, .flops_known = true});
  }
  if (std::size_t{config.capacity} * sizeof(Surfel) > ctx.limits().maxStorageBufferRange)
    throw std::invalid_argument("slam::SurfelMap: capacity exceeds the device's storage buffer range");
  // Cost models per invocation for the dispatch profile: a splat reads its surfel and one
  // depth/index word per covered pixel (the model maps' discs cover more than one, so the figure
  // is a lower bound); the cleanup copies a kept surfel. The association reads a surfel's two
  // rows, its grid pixel's front depth and the vertex and normal of ~6 pixels (the 2.5² pixels on
  // average whose window holds its grid pixel, at scale 4 and margin 3), ~60 flops for the surfel
  // and ~40 per pixel, and takes an atomic minimum at the compatible ones (a lower bound: one).
  const double offered = std::pow((double(config_.index_scale) + 2.0 * config_.search_margin) / config_.index_scale, 2.0);
  associate_.set_cost({.read_bytes = 36.0 + offered * 32.0, .written_bytes = 8, .flops = 60 + 40 * offered, .flops_known = true});
  splat_.set_cost({.read_bytes = sizeof(Surfel) + 4.0, .written_bytes = 4, .flops = 40, .flops_known = true});
  blend_.set_cost({.read_bytes = sizeof(Surfel) + 8.0, .written_bytes = 8, .flops = 60, .flops_known = true});
  cleanup_.set_cost({.read_bytes = sizeof(Surfel), .written_bytes = sizeof(Surfel) + 4.0, .flops = 4, .flops_known = true});
  const std::uint32_t zeros[4] = {0, 0, 0, 0};
  counters_.upload(zeros);
  claims_.raw().fill_bytes(0xFF);  // every claim released (record_fuse releases the live ones before each search)
}

const gpu::TypedKernel<shader::SurfelRenderParams>& SurfelMap::resolver(ImageSize target) const {
  if (resolve_packed_texels_ && gpu::texels_fit(ctx_, kPairs, target.pixels() * 8)) return *resolve_packed_texels_;
  return *resolve_packed_;
}

void SurfelMap::record_splat_two_pass(gpu::CommandStream& s, gpu::Buffer& depth, gpu::Buffer& index,
                                      shader::SurfelRenderParams p, std::array<std::uint32_t, 3> groups) {
  s.fill(depth, kNone);
  s.fill(index, kNone);
  for (const std::uint32_t mode : {0u, 1u}) {
    p.mode = mode;
    s.dispatch(splat_, {gpu::reads(current()), gpu::reads(counters_), gpu::reads_writes(depth), gpu::reads_writes(index)}, p,
               groups);
  }
}

SurfelMap::Rendered SurfelMap::record_render(gpu::CommandStream& s, RenderTarget& t, const glm::mat4& world_to_camera,
                                             float min_conf, float max_footprint_px, float blend_rel,
                                             const SecondView* second) {
  if (!(blend_rel >= 0.0f && blend_rel <= 0.1f))
    throw std::invalid_argument("slam::SurfelMap::record_render: blend window " + std::to_string(blend_rel) +
                                " outside [0, 0.1] (a fraction of the depth)");
  if (second) {
    if (!second->target || second->target == &t || second->target->size != t.size ||
        second->target->intrinsics != t.intrinsics)
      throw std::invalid_argument("slam::SurfelMap::record_render: the second target must be another of the same size and intrinsics");
    if (!(second->max_footprint_px >= 0.0f))
      throw std::invalid_argument("slam::SurfelMap::record_render: second footprint " +
                                  std::to_string(second->max_footprint_px) + " is negative");
  }
  shader::SurfelRenderParams p{.world_to_camera = world_to_camera,
                               .intrinsics = t.intrinsics,
                               .width = t.size.width,
                               .height = t.size.height,
                               .capacity = config_.capacity,
                               .count_slot = current_,
                               .min_conf = min_conf,
                               .near_m = config_.near_m,
                               .far_m = config_.far_m,
                               .mode = 0u,
                               .max_footprint = max_footprint_px,
                               .blend_rel = blend_rel,
                               .second_min_conf = 0.0f,
                               .second_footprint = -1.0f};
  const auto groups = splat_.groups_for(std::max(1u, upper_bound_));
  const double px = double(t.size.pixels());
  // Blended maps need the closest depth before the blend pass: the two-pass splat gives it.
  if (splat64_ && blend_rel == 0.0f) {
    s.fill(t.packed, kNone);
    if (second) {
      s.fill(second->target->packed, kNone);
      p.second_min_conf = second->min_conf;
      p.second_footprint = second->max_footprint_px;
    }
    gpu::Buffer& b = second ? second->target->packed.raw() : t.packed.raw();
    s.dispatch(*splat64_,
               {gpu::reads_rows(current(), kRows), gpu::reads(counters_), gpu::reads_writes(t.packed), gpu::reads_writes(b)}, p,
               groups);
    // Per pixel: the packed word, the drawn surfel; four model maps, index and depth.
    s.annotate({.read_bytes = px * (8 + sizeof(Surfel)), .written_bytes = px * (16 + 16 + 16 + 4 + 8), .flops = px * 30,
                .flops_known = true});
    // slam/surfel_resolve_packed of target r's packed words, in p.mode.
    auto resolve_into = [&](RenderTarget& r) {
      const auto& resolve = resolver(r.size);
      s.dispatch(resolve,
                 {gpu::reads_rows(current(), kRows), gpu::reads_rows(r.packed, kPairs), gpu::writes(r.vertices),
                  gpu::writes(r.normals), gpu::writes(r.colors), gpu::writes(r.intensity), gpu::writes(r.index),
                  gpu::writes(r.depth)},
                 p, resolve.groups_for(r.size.width, r.size.height));
    };
    resolve_into(t);
    if (second) {
      p.mode = 1u;  // index and depth only
      s.annotate({.read_bytes = px * 8, .written_bytes = px * 8, .flops = 0, .flops_known = true});
      resolve_into(*second->target);
    }
  } else {
    record_splat_two_pass(s, t.depth, t.index, p, groups);
    if (blend_rel > 0.0f) {
      s.fill(t.blend, 0u);
      s.dispatch(blend_, {gpu::reads(current()), gpu::reads(counters_), gpu::reads(t.depth), gpu::reads_writes(t.blend)}, p,
                 groups);
    }
    // Per pixel: index and depth words, the drawn surfel, four output maps.
    s.annotate({.read_bytes = px * (8 + sizeof(Surfel) + (blend_rel > 0.0f ? 4 * shader::blend_stride : 0)),
                .written_bytes = px * (16 + 16 + 16 + 4),
                .flops = px * 30,
                .flops_known = true});
    s.dispatch(resolve_,
               {gpu::reads(current()), gpu::reads(t.index), gpu::writes(t.vertices), gpu::writes(t.normals),
                gpu::writes(t.colors), gpu::writes(t.intensity), gpu::reads(t.depth), gpu::reads(t.blend)},
               p, resolve_.groups_for(t.size.width, t.size.height));
    if (second) {
      shader::SurfelRenderParams q = p;
      q.min_conf = second->min_conf;
      q.max_footprint = second->max_footprint_px;
      q.blend_rel = 0.0f;
      record_splat_two_pass(s, second->target->depth, second->target->index, q, groups);
    }
  }
  gradient_.record(s, t.intensity, t.gradient, t.size);
  Rendered out;
  out.target = {.target = &t, .world_to_camera = world_to_camera, .min_conf = min_conf,
                .max_footprint_px = max_footprint_px, .map_version = version_};
  if (second)
    out.second = {.target = second->target, .world_to_camera = world_to_camera, .min_conf = second->min_conf,
                  .max_footprint_px = second->max_footprint_px, .map_version = version_};
  return out;
}

void SurfelMap::record_fuse(gpu::CommandStream& s, const gpu::Buffer& vertices, const gpu::Buffer& normals,
                            const gpu::Buffer& rgba, const glm::mat4& camera_to_world, std::uint32_t frame) {
  const std::size_t pixels = frame_size_.pixels();
  vertices.check_range(0, pixels * 16, "slam/surfel_fuse vertices");
  normals.check_range(0, pixels * 16, "slam/surfel_fuse normals");
  rgba.check_range(0, pixels * 4, "slam/surfel_fuse colour");
  // Each surfel of the current map offers itself to the pixels near where it lands
  // (slam/surfel_associate): every confidence, at the frame's pose.
  const shader::SurfelAssociateParams ap = associate_params(config_, camera_to_world, intrinsics_, frame_size_, current_);
  const auto groups = associate_.groups_for(std::max(1u, upper_bound_));
  s.fill(association_, kNone);
  s.fill(front_, kNone);
  const auto associate = [&](std::uint32_t mode) {
    shader::SurfelAssociateParams q = ap;
    q.mode = mode;
    if (mode == kFrontPass)  // per surfel its two rows and one atomic minimum on the grid
      s.annotate({.read_bytes = 32.0 * upper_bound_, .written_bytes = 4.0 * upper_bound_,
                  .flops = 60.0 * upper_bound_, .flops_known = true});
    const auto rows = gpu::reads_rows(current(), kRows), v = gpu::reads_rows(vertices, kRows, 0, pixels * 16),
               n = gpu::reads_rows(normals, kRows, 0, pixels * 16);
    if (one_pass(ctx_, config_))
      s.dispatch(associate_,
                 {rows, v, n, gpu::reads(counters_), gpu::reads_writes(front_), gpu::reads_rows(front_, kWords),
                  gpu::reads_writes(grid_ids_), gpu::reads_writes(association_)},
                 q, groups);
    else
      s.dispatch(associate_,
                 {rows, v, n, gpu::reads(counters_), gpu::reads_writes(front_), gpu::reads_rows(front_, kWords),
                  gpu::reads_writes(grid_ids_), gpu::reads_writes(association_distance_), gpu::reads_writes(association_)},
                 q, groups);
  };
  // The grid's front depths, then the offers of the surfels at them (two passes without 64-bit atomics).
  if (!one_pass(ctx_, config_)) s.fill(association_distance_, kNone);
  associate(kFrontPass);
  associate(0u);
  if (!one_pass(ctx_, config_)) associate(1u);

  const double px = double(pixels);
  // Every claim of a live surfel released (ids below the host's bound on the count): mode 1 then
  // only reads the claims, through a texel view where the variant has one.
  if (upper_bound_ > 0) s.fill(claims_, kNone, 0, std::size_t{std::min(upper_bound_, config_.capacity)} * 4);
  const auto fgroups = fuse_.groups_for(frame_size_.width, frame_size_.height);
  shader::SurfelFuseParams fp = fuse_params(config_, camera_to_world, intrinsics_, frame_size_, current_, frame);
  for (std::uint32_t mode = 0; mode < 2; ++mode) {
    fp.mode = mode;
    // Mode 0 reads the pixel's association and its surfel's id and claims the surfel; mode 1 reads
    // the vertex, normal, colour, association, id and claim and rewrites the surfel's three rows
    // (the label row stays).
    if (mode == 0)
      s.annotate({.read_bytes = px * 8, .written_bytes = px * 4, .flops = px, .flops_known = true});
    else
      s.annotate({.read_bytes = px * (32 + 4 + 4 + 4 + 4 + 48), .written_bytes = px * 48, .flops = px * 80, .flops_known = true});
    s.dispatch(fuse_,
               {gpu::reads_rows(vertices, kRows, 0, pixels * 16), gpu::reads_rows(normals, kRows, 0, pixels * 16),
                gpu::reads_rows(rgba, kWords, 0, pixels * 4), gpu::reads_rows(association_, kWords),
                gpu::reads_writes(current()), gpu::reads_writes(counters_), gpu::reads_writes(claims_),
                gpu::reads_rows(current(), kRows), gpu::reads_rows(claims_, kWords), gpu::reads_rows(grid_ids_, kWords)},
               fp, fgroups);
  }
  upper_bound_ = static_cast<std::uint32_t>(std::min<std::size_t>(config_.capacity, upper_bound_ + pixels));
  ++version_;
}

void SurfelMap::record_cleanup(gpu::CommandStream& s, std::uint32_t frame) {
  const std::uint32_t src = current_, dst = 1 - current_;
  s.fill(counters_, 0u, dst * 4, 4);
  const std::uint32_t dispatched = std::max(1u, upper_bound_);
  const shader::SurfelCleanupParams p{.capacity = config_.capacity,
                                      .src_slot = src,
                                      .dst_slot = dst,
                                      .frame = frame,
                                      .stable_conf = config_.stable_conf,
                                      .max_unseen = config_.max_unseen,
                                      .dispatched = dispatched,
                                      .pad1 = 0u};
  s.dispatch(cleanup_,
             {gpu::reads_rows(surfels_[src], VK_FORMAT_R32G32B32A32_UINT), gpu::writes(surfels_[dst]),
              gpu::reads_writes(counters_), gpu::writes(remap_)},
             p,
             cleanup_.groups_for(dispatched));
  current_ = dst;
  remap_count_ = std::min(dispatched, config_.capacity);
  ++compactions_;
  ++version_;
}

SurfelCounts SurfelMap::sync() {
  const auto c = counters_.download();
  counts_.surfels = std::min(c[current_], config_.capacity);
  counts_.refused = c[kRefused];
  counts_.removed = c[kRemoved];
  upper_bound_ = counts_.surfels;
  return counts_;
}

std::vector<Surfel> SurfelMap::download() {
  std::vector<Surfel> out(counts_.surfels);
  if (!out.empty()) current().download(out);
  return out;
}

void SurfelMap::upload(std::span<const Surfel> surfels) {
  if (surfels.size() > config_.capacity) throw std::invalid_argument("slam::SurfelMap::upload: over capacity");
  current().upload(surfels);
  auto c = counters_.download();
  c[current_] = static_cast<std::uint32_t>(surfels.size());
  counters_.upload(c);
  counts_.surfels = upper_bound_ = static_cast<std::uint32_t>(surfels.size());
  ++version_;
}

namespace {

// Calls visit(pixel index, x, y, footprint) for every pixel a drawn surfel covers, as
// slam/surfel_splat's loop does (the same common/surfel_footprint.glsl functions).
template <class Visit>
void for_each_splat(const Surfel& s, ImageSize size, glm::vec4 k, const glm::mat4& w2c, float min_conf,
                    float max_footprint, float near_m, float far_m, Visit&& visit) {
  const shader::SurfelRenderParams p{.world_to_camera = w2c,
                                     .intrinsics = k,
                                     .width = size.width,
                                     .height = size.height,
                                     .capacity = 0u,
                                     .count_slot = 0u,
                                     .min_conf = min_conf,
                                     .near_m = near_m,
                                     .far_m = far_m,
                                     .mode = 0u,
                                     .max_footprint = max_footprint,
                                     .blend_rel = 0.0f,
                                     .second_min_conf = 0.0f,
                                     .second_footprint = -1.0f};
  const shader::SplatFootprint f = shader::splat_footprint(s, p);
  if (!f.drawn) return;
  for (int dy = -f.reach; dy <= f.reach; ++dy)
    for (int dx = -f.reach; dx <= f.reach; ++dx) {
      if (!shader::splat_covers(f, dx, dy, size.width, size.height)) continue;
      const int x = f.centre.x + dx, y = f.centre.y + dy;
      visit(std::size_t(y) * size.width + x, x, y, f);
    }
}

}  // namespace

std::vector<std::uint32_t> surfel_splat_cpu(std::span<const Surfel> surfels, ImageSize size, glm::vec4 k,
                                            const glm::mat4& w2c, float min_conf, float max_footprint,
                                            float near_m, float far_m) {
  std::vector<float> depth(size.pixels(), INFINITY);
  std::vector<std::uint32_t> index(size.pixels(), kNone);
  for (std::uint32_t id = 0; id < surfels.size(); ++id)
    for_each_splat(surfels[id], size, k, w2c, min_conf, max_footprint, near_m, far_m,
                   [&](std::size_t j, int, int, const shader::SplatFootprint& f) {
                     if (f.pc.z < depth[j] || (f.pc.z == depth[j] && id < index[j])) {
                       depth[j] = f.pc.z;
                       index[j] = id;
                     }
                   });
  return index;
}

BlendedModel surfel_blend_cpu(std::span<const Surfel> surfels, ImageSize size, glm::vec4 k, const glm::mat4& w2c,
                              float min_conf, float max_footprint, float near_m, float far_m, float rel) {
  std::vector<float> depth(size.pixels(), INFINITY);
  for (const Surfel& s : surfels)
    for_each_splat(s, size, k, w2c, min_conf, max_footprint, near_m, far_m,
                   [&](std::size_t j, int, int, const shader::SplatFootprint& f) { depth[j] = std::min(depth[j], f.pc.z); });
  std::vector<glm::ivec4> shares(size.pixels(), glm::ivec4(0));
  std::vector<int> weights(size.pixels(), 0);
  for (const Surfel& s : surfels)
    for_each_splat(s, size, k, w2c, min_conf, max_footprint, near_m, far_m,
                   [&](std::size_t j, int x, int y, const shader::SplatFootprint& f) {
                     if (!shader::in_blend_window(f.pc.z, depth[j], rel)) return;
                     const int w = shader::blend_weight(s.pos_conf.w);
                     shares[j] += shader::blend_share(
                         shader::ray_plane_depth(k, float(x), float(y), f.pc, f.nc, depth[j], rel), depth[j], f.nc, w);
                     weights[j] += w;
                   });
  BlendedModel out{std::vector<glm::vec4>(size.pixels(), glm::vec4(0.0f)),
                   std::vector<glm::vec4>(size.pixels(), glm::vec4(0.0f))};
  for (std::size_t j = 0; j < size.pixels(); ++j) {
    if (weights[j] == 0) continue;
    const float x = float(j % size.width), y = float(j / size.width);
    out.vertices[j] = glm::vec4(shader::blended_vertex(k, x, y, depth[j], shares[j].x, weights[j]), 1.0f);
    out.normals[j] = glm::vec4(shader::blended_normal(glm::ivec3(shares[j].y, shares[j].z, shares[j].w)), 1.0f);
  }
  return out;
}

FuseReference surfel_fuse_cpu(std::span<const Surfel> surfels, std::span<const glm::vec4> vertices,
                              std::span<const glm::vec4> normals, std::span<const std::uint32_t> rgba, ImageSize size,
                              glm::vec4 k, const glm::mat4& camera_to_world, std::uint32_t frame,
                              const SurfelMapConfig& config) {
  if (vertices.size() != size.pixels() || normals.size() != size.pixels() || rgba.size() != size.pixels())
    throw std::invalid_argument("slam::surfel_fuse_cpu: frame buffers do not match the frame size");
  // The association: every surfel in front on its grid pixel offers itself to the pixels near
  // where it lands; each pixel keeps the least (distance, grid pixel), the minimum the kernel's
  // atomics take.
  const shader::SurfelAssociateParams ap = associate_params(config, camera_to_world, k, size, 0u);
  const shader::SurfelFuseParams p = fuse_params(config, camera_to_world, k, size, 0u, frame);
  std::vector<std::uint32_t> association(size.pixels(), kNone), claims(surfels.size(), kNone);
  std::vector<float> distance(size.pixels(), INFINITY);
  std::vector<std::size_t> at(size.pixels(), SIZE_MAX);  // the grid pixel of the pixel's surfel
  // Only the nearest in depth of the surfels landing on one grid pixel offer themselves.
  const std::size_t grid_width = std::size_t(size.width) * config.index_scale;
  std::vector<float> front(size.pixels() * config.index_scale * config.index_scale, INFINITY);
  const auto grid = [&](const shader::FuseLanding& l) { return std::size_t(l.q.y) * grid_width + std::size_t(l.q.x); };
  for (const Surfel& s : surfels) {
    const shader::FuseLanding l = shader::fuse_landing(s, ap);
    if (l.drawn) front[grid(l)] = std::min(front[grid(l)], l.pc.z);
  }
  for (std::uint32_t id = 0; id < surfels.size(); ++id) {
    const shader::FuseLanding l = shader::fuse_landing(surfels[id], ap);
    if (!l.drawn || l.pc.z != front[grid(l)]) continue;
    const shader::FuseCandidates c =
        shader::fuse_candidates(l.q, int(config.index_scale), int(config.search_margin), size.width, size.height);
    for (int y = c.lo.y; y <= c.hi.y; ++y)
      for (int x = c.lo.x; x <= c.hi.x; ++x) {
        const std::size_t i = std::size_t(y) * size.width + std::size_t(x);
        const float d2 = shader::fuse_claim_distance2(l, vertices[i], normals[i], ap.max_depth_diff, ap.depth_diff_rel,
                                                      ap.min_normal_cos);
        if (d2 < 0.0f) continue;
        if (d2 < distance[i] || (d2 == distance[i] && grid(l) < at[i])) {
          distance[i] = d2;
          at[i] = grid(l);
          association[i] = id;
        }
      }
  }
  // Pass 1: the lowest pixel id claims each associated surfel (the kernel's atomicMin).
  for (std::uint32_t i = 0; i < size.pixels(); ++i)
    if (association[i] != kNone) claims[association[i]] = std::min(claims[association[i]], i);
  // Pass 2: claim winners merge, pixels without a surfel make one.
  FuseReference out;
  out.surfels.assign(surfels.begin(), surfels.end());
  for (std::uint32_t i = 0; i < size.pixels(); ++i) {
    const shader::FusePixel f = shader::fuse_pixel(vertices[i], normals[i], p);
    if (!f.valid) continue;
    const float x = float(i % size.width), y = float(i / size.width);
    const glm::vec3 rgb = shader::fuse_rgb(rgba[i]);
    const float alpha = shader::surfel_alpha(x, y, float(size.width), float(size.height), p.sigma);
    const float radius = shader::surfel_radius(vertices[i].z, k.x, normals[i].z);
    const std::uint32_t best = association[i];
    if (best == kNone) {
      out.appended.push_back(shader::surfel_new(f.p, f.n, rgb, radius, alpha, p.frame));
      out.appended_from.push_back(i);
    } else if (claims[best] != i) {
      ++out.lost_claim;
    } else {
      ++out.merged;
      out.coarser += radius > p.coarsen_ratio * surfels[best].normal_radius.w;
      out.surfels[best] = shader::surfel_merge(surfels[best], f.p, f.n, rgb, radius, alpha, p.frame, p.coarsen_ratio);
    }
  }
  return out;
}

std::vector<std::uint32_t> surfel_cleanup_cpu(std::span<const Surfel> surfels, std::uint32_t frame,
                                              const SurfelMapConfig& config) {
  std::vector<std::uint32_t> kept;
  for (std::uint32_t id = 0; id < surfels.size(); ++id)
    if (shader::surfel_keep(surfels[id], float(frame), config.stable_conf, float(config.max_unseen))) kept.push_back(id);
  return kept;
}

}  // namespace semap::slam
