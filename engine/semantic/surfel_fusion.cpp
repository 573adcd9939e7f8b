#include "semantic/surfel_fusion.hpp"

#include <cmath>

namespace semap::shader {
#include "common/camera.glsl"
#include "common/fusion.glsl"
}

namespace semap::semantic {

SurfelFusion::SurfelFusion(gpu::Context& ctx, std::uint32_t surfel_capacity, std::uint32_t classes, std::uint32_t cell)
    : capacity_(surfel_capacity),
      classes_(classes),
      cell_(cell),
      update_(ctx, "semantic/surfel_fusion", gpu::linear_workgroup(ctx)),
      class_map_(ctx, "semantic/surfel_class_map", gpu::image_workgroup(ctx)),
      probabilities_(ctx, std::size_t{surfel_capacity} * classes, "per-surfel probabilities") {
  probabilities_.raw().fill_bytes(0);  // never observed: the update starts from the uniform prior
}

void SurfelFusion::record_update(gpu::CommandStream& s, const gpu::Buffer& surfels, std::uint32_t surfel_count,
                                 const gpu::Buffer& index, const gpu::Buffer& prob, const glm::mat4& world_to_camera,
                                 glm::vec4 intrinsics, ImageSize size) {
  if (surfel_count > capacity_) throw std::out_of_range("semantic/surfel_fusion: more surfels than its capacity");
  if (surfel_count == 0) return;
  const ImageSize cells{size.width / cell_, size.height / cell_};
  index.check_range(0, size.pixels() * 4, "semantic/surfel_fusion index");
  prob.check_range(0, cells.pixels() * classes_ * 4, "semantic/surfel_fusion probabilities");
  surfels.check_range(0, std::size_t{surfel_count} * sizeof(shader::Surfel), "semantic/surfel_fusion surfels");
  const shader::SurfelFusionParams p{world_to_camera, intrinsics, size.width, size.height, cells.width, cells.height,
                                     classes_, surfel_count, cell_, 0u};
  s.dispatch(update_, {gpu::reads(surfels), gpu::reads(index), gpu::reads(prob), gpu::reads_writes(probabilities_)}, p,
             update_.groups_for(surfel_count));
}

void SurfelFusion::record_class_map(gpu::CommandStream& s, const gpu::Buffer& index, gpu::Buffer& classes,
                                    gpu::Buffer& class_prob, ImageSize size) const {
  const shader::LabelRenderParams p{size.width, size.height, classes_, capacity_};
  s.dispatch(class_map_, {gpu::reads(index), gpu::reads(probabilities_), gpu::writes(classes), gpu::writes(class_prob)},
             p, class_map_.groups_for(size.width, size.height));
}

void surfel_fusion_cpu(std::span<const shader::Surfel> surfels, std::span<const std::uint32_t> index,
                       std::span<const float> prob, const glm::mat4& world_to_camera, glm::vec4 intrinsics,
                       ImageSize size, std::uint32_t cell, std::uint32_t classes, std::span<float> sp) {
  const ImageSize cells{size.width / cell, size.height / cell};
  for (std::uint32_t s = 0; s < surfels.size(); ++s) {
    const glm::vec3 q = glm::vec3(world_to_camera * glm::vec4(glm::vec3(surfels[s].pos_conf), 1.0f));
    if (q.z <= 0.0f) continue;
    const glm::vec2 uv = shader::project(intrinsics, q);
    const int x = static_cast<int>(std::floor(uv.x + 0.5f)), y = static_cast<int>(std::floor(uv.y + 0.5f));
    if (x < 0 || y < 0 || x >= static_cast<int>(size.width) || y >= static_cast<int>(size.height)) continue;
    if (index[std::size_t(y) * size.width + x] != s) continue;
    const std::size_t v = std::min<std::uint32_t>(y / cell, cells.height - 1) * cells.width +
                          std::min<std::uint32_t>(x / cell, cells.width - 1);
    float prior = 0, total = 0;
    for (std::uint32_t c = 0; c < classes; ++c) prior += sp[s * classes + c];
    for (std::uint32_t c = 0; c < classes; ++c)
      total += sp[s * classes + c] = shader::bayes_probability(sp[s * classes + c], prob[c * cells.pixels() + v], prior);
    for (std::uint32_t c = 0; c < classes; ++c)
      sp[s * classes + c] = total > 1e-30f ? sp[s * classes + c] / total : prob[c * cells.pixels() + v];
  }
}

}  // namespace semap::semantic
