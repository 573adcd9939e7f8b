#include "slam/icp_reduce.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace semap::shader {
#include "common/camera.glsl"
#include "common/tracking.glsl"
}

namespace semap::slam {
namespace {

template <typename T>
IcpSystem unpack(std::span<const T> s) {
  IcpSystem sys;
  int k = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = a; b < 6; ++b) sys.H(a, b) = sys.H(b, a) = s[k++];
  for (int a = 0; a < 6; ++a) sys.b(a) = s[21 + a];
  sys.error = s[27];
  sys.inliers = s[28];
  sys.photometric_error = s[29];
  sys.photometric_count = s[30];
  return sys;
}

void add_row(std::array<double, kIcpRowFloats>& acc, const shader::JacobianRow& row, double w) {
  const double j[6] = {row.jt.x, row.jt.y, row.jt.z, row.jr.x, row.jr.y, row.jr.z};
  int k = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = a; b < 6; ++b) acc[k++] += w * j[a] * j[b];
  for (int a = 0; a < 6; ++a) acc[21 + a] += w * j[a] * row.r;
}

glm::vec4 sample_gradient(const IcpModelCpu& m, glm::vec2 uv) {
  const int x0 = int(std::floor(uv.x)), y0 = int(std::floor(uv.y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= int(m.size.width) || y0 + 1 >= int(m.size.height)) return glm::vec4(0.0f);
  const glm::vec2 f = uv - glm::vec2(x0, y0);
  const std::size_t base = std::size_t(y0) * m.size.width + x0;
  const glm::vec4 g00 = m.gradient[base], g10 = m.gradient[base + 1];
  const glm::vec4 g01 = m.gradient[base + m.size.width], g11 = m.gradient[base + m.size.width + 1];
  if (g00.w == 0.0f || g10.w == 0.0f || g01.w == 0.0f || g11.w == 0.0f) return glm::vec4(0.0f);
  return glm::mix(glm::mix(g00, g10, f.x), glm::mix(g01, g11, f.x), f.y);
}

// The texel and storage builds (of the global- or the rolling-shutter kernel) with their constants.
template <typename TexelId, typename StorageId>
gpu::TexelVariants<shader::IcpParams> variants(gpu::Context& ctx, const TexelId& texels, const StorageId& storage,
                                          gpu::MapReads reads, float photometric_huber, float conf_full,
                                          float dist_ref_depth) {
  return gpu::TexelVariants<shader::IcpParams>(ctx, texels, storage, gpu::linear_workgroup(ctx), reads,
                                          gpu::SpecConstants()
                                              .set(texels.PHOTO_HUBER, photometric_huber)
                                              .set(texels.CONF_FULL, conf_full)
                                              .set(texels.DIST_REF_DEPTH, dist_ref_depth),
                                          gpu::SpecConstants()
                                              .set(storage.PHOTO_HUBER, photometric_huber)
                                              .set(storage.CONF_FULL, conf_full)
                                              .set(storage.DIST_REF_DEPTH, dist_ref_depth));
}

// One motion slot per reduction, each at an offset a storage binding may start at.
std::size_t motion_stride(const gpu::Context& ctx) {
  const std::size_t align = std::max<std::size_t>(1, ctx.limits().minStorageBufferOffsetAlignment);
  return (sizeof(shader::IcpMotion) + align - 1) / align * align;
}

}  // namespace

IcpSystem unpack_icp_system(std::span<const float> sums) { return unpack(sums); }
IcpSystem unpack_icp_system(std::span<const double> sums) { return unpack(sums); }

IcpReduce::IcpReduce(gpu::Context& ctx, float photometric_huber, float conf_full, float dist_ref_depth,
                     std::uint32_t max_groups, gpu::MapReads reads, bool rolling_shutter)
    : kernels_(rolling_shutter ? variants(ctx, kernels::slam_icp_reduce_rs_texels, kernels::slam_icp_reduce_rs, reads,
                                          photometric_huber, conf_full, dist_ref_depth)
                               : variants(ctx, kernels::slam_icp_reduce_texels, kernels::slam_icp_reduce, reads,
                                          photometric_huber, conf_full, dist_ref_depth)),
      // One row per subgroup; sized for subgroups of one lane, whatever the device reports.
      partials_(ctx, std::size_t{max_groups} * kernels_.workgroup().x * kIcpRowFloats * sizeof(float),
                "icp partials"),
      groups_done_(ctx, 4, "icp finished subgroups"),
      motion_(ctx, std::size_t{kMotionSlots} * motion_stride(ctx), "icp rolling-shutter motion", gpu::MemoryUse::readback),
      motion_stride_(motion_stride(ctx)),
      rolling_shutter_(rolling_shutter),
      max_groups_(max_groups),
      subgroup_size_(ctx.info().subgroup_size),
      photometric_huber_(photometric_huber),
      conf_full_(conf_full),
      dist_ref_depth_(dist_ref_depth) {
  groups_done_.fill_bytes(0);
  motion_.fill_bytes(0);
}

// The largest view is one texel per pixel of the larger map (RGBA32F; the intensity is R32F).
bool IcpReduce::reads_texels(ImageSize frame, ImageSize model) const {
  return kernels_.reads_texels(std::max(frame.pixels(), model.pixels()));
}

void IcpReduce::record(gpu::CommandStream& s, const IcpFrame& frame, const IcpModel& model,
                       const shader::IcpParams& params, gpu::Buffer& out, std::size_t out_offset_floats,
                       const shader::IcpMotion& motion) {
  frame.vertices.check_range(0, frame.size.pixels() * 16, "slam/icp_reduce frame vertices");
  frame.normals.check_range(0, frame.size.pixels() * 16, "slam/icp_reduce frame normals");
  frame.intensity.check_range(0, frame.size.pixels() * 4, "slam/icp_reduce frame intensity");
  model.vertices.check_range(0, model.size.pixels() * 16, "slam/icp_reduce model vertices");
  model.normals.check_range(0, model.size.pixels() * 16, "slam/icp_reduce model normals");
  model.gradient.check_range(0, model.size.pixels() * 16, "slam/icp_reduce model gradient");
  model.colors.check_range(0, model.size.pixels() * 16, "slam/icp_reduce model colours");
  const bool texels = reads_texels(frame.size, model.size);
  gpu::TypedKernel<shader::IcpParams>& k = kernels_.kernel(texels);
  const std::uint32_t wg = k.workgroup().x;
  const auto pixels = static_cast<std::uint32_t>(frame.size.pixels());
  const std::uint32_t groups = std::max(1u, std::min(max_groups_, (pixels + wg - 1) / wg));
  // Every pixel counted as associated: frame vertex, normal (and intensity) once, the model's
  // vertex and normal (and gradient) at its projection; ~170 flops for the ICP row and its
  // 27 weighted products, ~150 more for the photometric row (common/tracking.glsl). The same
  // bytes through either variant.
  const bool rgb = params.rgb_weight > 0.0f;
  const double rows = double(groups) * wg / std::max(1u, subgroup_size_);
  s.annotate({.read_bytes = double(pixels) * (32 + 32 + (rgb ? 4 + 16 : 0) + (conf_full_ > 0.0f ? 16 : 0)) +
                            rows * kIcpRowFloats * 4,
              .written_bytes = (rows + 1) * kIcpRowFloats * 4,
              .flops = double(pixels) * (170 + (rgb ? 150 : 0)),
              .flops_known = true});
  // Each map bound as exactly its pixels (a texel view, or a storage range of the same bytes).
  const std::size_t fp = frame.size.pixels(), mp = model.size.pixels();
  const std::size_t slot = std::size_t{motion_slot_} * motion_stride_;
  motion_slot_ = (motion_slot_ + 1) % kMotionSlots;
  if (rolling_shutter_) motion_.write(std::as_bytes(std::span(&motion, 1)), slot);
  const auto vec4s = [&](const gpu::Buffer& b, std::size_t n) { return gpu::map_input(b, gpu::MapElement::vec4, n, texels); };
  std::vector<gpu::BufferUse> uses{
      vec4s(frame.vertices, fp), vec4s(frame.normals, fp), gpu::map_input(frame.intensity, gpu::MapElement::f32, fp, texels),
      vec4s(model.vertices, mp), vec4s(model.normals, mp), vec4s(model.gradient, mp),
      gpu::reads_writes(partials_, 0, std::size_t{groups} * wg * kIcpRowFloats * 4),
      gpu::writes(out, out_offset_floats * 4, kIcpRowFloats * 4), gpu::reads_writes(groups_done_),
      vec4s(model.colors, mp)};
  if (rolling_shutter_) uses.push_back(gpu::reads(motion_, slot, sizeof(shader::IcpMotion)));
  s.dispatch(k, std::span<const gpu::BufferUse>(uses), &params, sizeof(params), {groups, 1, 1});
}

std::array<double, kIcpRowFloats> icp_reduce_cpu(const IcpFrameCpu& frame, const IcpModelCpu& model,
                                                 const shader::IcpParams& p, float photometric_huber,
                                                 float conf_full, float dist_ref_depth, const shader::IcpMotion* motion) {
  if (conf_full > 0.0f && model.colors.size() != model.size.pixels())
    throw std::invalid_argument("icp_reduce_cpu: confidence weights need the model's colour map (" +
                                std::to_string(model.colors.size()) + " of " +
                                std::to_string(model.size.pixels()) + " pixels)");
  std::array<double, kIcpRowFloats> acc{};
  const glm::mat3 rot(p.frame_to_model);
  for (std::size_t i = 0; i < frame.size.pixels(); ++i) {
    const glm::vec4 v = frame.vertices[i], n = frame.normals[i];
    if (v.w == 0.0f || n.w == 0.0f) continue;
    glm::vec3 vf(v), nf(n);
    if (motion) {
      const float d = shader::rolling_shutter_offset(std::uint32_t(i / frame.size.width), frame.size.height,
                                                     motion->omega.w);
      vf = shader::rolling_shutter_point(vf, d, glm::vec3(motion->omega), glm::vec3(motion->velocity));
      nf = shader::rolling_shutter_normal(nf, d, glm::vec3(motion->omega));
    }
    const glm::vec3 q = glm::vec3(p.frame_to_model * glm::vec4(vf, 1.0f));
    if (q.z <= 0.0f) continue;
    const glm::vec3 nq = rot * nf;
    const glm::vec2 uv = shader::project(p.model_intrinsics, q);
    const int px = int(std::floor(uv.x + 0.5f)), py = int(std::floor(uv.y + 0.5f));
    if (px < 0 || py < 0 || px >= int(model.size.width) || py >= int(model.size.height)) continue;
    const std::size_t j = std::size_t(py) * model.size.width + px;
    const glm::vec4 vm = model.vertices[j], nm = model.normals[j];
    if (vm.w == 0.0f || nm.w == 0.0f) continue;
    if (!shader::icp_compatible(q, nq, glm::vec3(vm), glm::vec3(nm),
                                shader::association_distance(p.max_dist, q.z, dist_ref_depth), p.min_normal_cos))
      continue;
    const auto row = shader::icp_row(q, glm::vec3(vm), glm::vec3(nm));
    const double w = shader::robust_weight(row.r, p.huber, p.robust.x);
    const double cw = conf_full > 0.0f ? shader::confidence_weight(model.colors[j].w, conf_full) : 1.0;
    add_row(acc, row, cw * w);
    acc[27] += w * row.r * row.r;
    acc[28] += 1.0;
    if (p.rgb_weight > 0.0f) {
      const glm::vec4 g = sample_gradient(model, uv);
      if (g.w > 0.999f) {
        const auto pr = shader::photometric_row(q, p.model_intrinsics, frame.intensity[i], glm::vec3(g));
        const double wp = shader::robust_weight(pr.r, p.robust.y > 0.0f ? p.robust.y : photometric_huber, p.robust.z);
        add_row(acc, pr, cw * p.rgb_weight * wp);
        acc[29] += wp * pr.r * pr.r;
        acc[30] += 1.0;
      }
    }
  }
  return acc;
}

}  // namespace semap::slam
