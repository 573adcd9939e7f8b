#include "semantic/surfel_fusion.hpp"

#include <cmath>

namespace semap::shader {
#include "common/camera.glsl"
#include "common/fusion.glsl"
}

namespace semap::semantic {

SurfelFusion::SurfelFusion(gpu::Context& ctx, std::uint32_t surfel_capacity, std::uint32_t classes, std::uint32_t cell,
                           slam::DepthTolerance visibility)
    : capacity_(surfel_capacity),
      classes_(classes),
      cell_(cell),
      visibility_(visibility),
      update_(ctx, kernels::semantic_surfel_fusion, gpu::linear_workgroup(ctx)),
      compact_(ctx, kernels::semantic_surfel_compact, gpu::linear_workgroup(ctx)),
      class_map_(ctx, kernels::semantic_surfel_class_map, gpu::image_workgroup(ctx)),
      probabilities_{gpu::TypedBuffer<float>(ctx, std::size_t{surfel_capacity} * classes, "per-surfel probabilities A"),
                     gpu::TypedBuffer<float>(ctx, std::size_t{surfel_capacity} * classes, "per-surfel probabilities B")},
      stamps_{gpu::TypedBuffer<std::uint32_t>(ctx, surfel_capacity, "per-surfel stamps A"),
              gpu::TypedBuffer<std::uint32_t>(ctx, surfel_capacity, "per-surfel stamps B")} {
  // Stamp 0 belongs to no surfel (stamps are creation frame + 1): every slot starts unobserved.
  for (auto& s : stamps_) s.raw().fill_bytes(0);
}

void SurfelFusion::record_update(gpu::CommandStream& s, const gpu::Buffer& surfels, std::uint32_t surfel_count,
                                 const gpu::Buffer& depth, const gpu::Buffer& prob, const glm::mat4& world_to_camera,
                                 glm::vec4 intrinsics, ImageSize size) {
  if (surfel_count > capacity_) throw std::out_of_range("semantic/surfel_fusion: more surfels than its capacity");
  if (surfel_count == 0) return;
  const ImageSize cells{size.width / cell_, size.height / cell_};
  depth.check_range(0, size.pixels() * 4, "semantic/surfel_fusion depth");
  prob.check_range(0, cells.pixels() * classes_ * 4, "semantic/surfel_fusion probabilities");
  surfels.check_range(0, std::size_t{surfel_count} * sizeof(shader::Surfel), "semantic/surfel_fusion surfels");
  const shader::SurfelFusionParams p{.world_to_camera = world_to_camera,
                                     .intrinsics = intrinsics,
                                     .width = size.width,
                                     .height = size.height,
                                     .cells_x = cells.width,
                                     .cells_y = cells.height,
                                     .classes = classes_,
                                     .surfel_count = surfel_count,
                                     .cell = cell_,
                                     .pad0 = 0u,
                                     .depth_tol_abs = visibility_.abs,
                                     .depth_tol_rel = visibility_.rel,
                                     .pad1 = 0u,
                                     .pad2 = 0u};
  s.dispatch(update_,
             {gpu::reads(surfels), gpu::reads(depth), gpu::reads(prob), gpu::reads_writes(probabilities()),
              gpu::reads_writes(stamps())},
             p, update_.groups_for(surfel_count));
}

void SurfelFusion::record_compact(gpu::CommandStream& s, const gpu::Buffer& remap, std::uint32_t remap_count) {
  if (remap_count > capacity_) throw std::out_of_range("semantic/surfel_compact: remap beyond the capacity");
  const int next = 1 - current_;
  if (remap_count > 0) {
    remap.check_range(0, std::size_t{remap_count} * 4, "semantic/surfel_compact remap");
    const shader::SurfelCompactParams p{.remap_count = remap_count, .classes = classes_, .pad0 = 0u, .pad1 = 0u};
    s.dispatch(compact_,
               {gpu::reads(remap), gpu::reads(probabilities_[current_]), gpu::reads(stamps_[current_]),
                gpu::writes(probabilities_[next]), gpu::writes(stamps_[next])},
               p, compact_.groups_for(remap_count));
  }
  current_ = next;
}

void SurfelFusion::record_class_map(gpu::CommandStream& s, const gpu::Buffer& index, const gpu::Buffer& surfels,
                                    gpu::Buffer& classes, gpu::Buffer& class_prob, ImageSize size) {
  const shader::SurfelClassMapParams p{.width = size.width,
                                       .height = size.height,
                                       .classes = classes_,
                                       .surfel_capacity = capacity_};
  s.dispatch(class_map_,
             {gpu::reads(index), gpu::reads(surfels), gpu::reads(probabilities()), gpu::reads(stamps()),
              gpu::writes(classes), gpu::writes(class_prob)},
             p, class_map_.groups_for(size.width, size.height));
}

void surfel_fusion_cpu(std::span<const shader::Surfel> surfels, std::span<const std::uint32_t> depth,
                       std::span<const float> prob, const glm::mat4& world_to_camera, glm::vec4 intrinsics,
                       ImageSize size, std::uint32_t cell, std::uint32_t classes, std::span<float> sp,
                       std::span<std::uint32_t> stamps, slam::DepthTolerance visibility) {
  const ImageSize cells{size.width / cell, size.height / cell};
  for (std::uint32_t s = 0; s < surfels.size(); ++s) {
    const glm::vec3 q = glm::vec3(world_to_camera * glm::vec4(glm::vec3(surfels[s].pos_conf), 1.0f));
    if (q.z <= 0.0f) continue;
    const glm::vec2 uv = shader::project(intrinsics, q);
    const int x = static_cast<int>(std::floor(uv.x + 0.5f)), y = static_cast<int>(std::floor(uv.y + 0.5f));
    if (x < 0 || y < 0 || x >= static_cast<int>(size.width) || y >= static_cast<int>(size.height)) continue;
    if (!shader::visible_at(q.z, depth[std::size_t(y) * size.width + x], visibility.abs, visibility.rel)) continue;
    const std::size_t v = std::min<std::uint32_t>(y / cell, cells.height - 1) * cells.width +
                          std::min<std::uint32_t>(x / cell, cells.width - 1);
    const std::uint32_t stamp = surfels[s].label_created.y + 1;
    float prior = 0, total = 0;
    if (stamps[s] == stamp)
      for (std::uint32_t c = 0; c < classes; ++c) prior += sp[s * classes + c];
    for (std::uint32_t c = 0; c < classes; ++c)
      total += sp[s * classes + c] =
          shader::bayes_probability(prior > 0 ? sp[s * classes + c] : 0.0f, prob[c * cells.pixels() + v], prior);
    for (std::uint32_t c = 0; c < classes; ++c)
      sp[s * classes + c] = total > 1e-30f ? sp[s * classes + c] / total : prob[c * cells.pixels() + v];
    stamps[s] = stamp;
  }
}

}  // namespace semap::semantic
