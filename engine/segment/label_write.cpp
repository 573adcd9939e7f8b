#include "segment/label_write.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semap::shader {
#include "common/camera.glsl"
#include "common/label.glsl"
}

namespace semap::segment {

LabelWrite::LabelWrite(gpu::Context& ctx, std::uint32_t max_confidence, slam::DepthTolerance visibility,
                       bool texel_reads)
    : max_confidence_(max_confidence),
      visibility_(visibility),
      write_(ctx, kernels::segment_label_write_texels, kernels::segment_label_write, gpu::linear_workgroup(ctx),
             texel_reads ? gpu::MapReads::automatic : gpu::MapReads::storage),
      histogram_(ctx, kernels::segment_label_histogram, gpu::linear_workgroup(ctx)) {
  // Per surfel, for the dispatch profile: the histogram reads the label word and adds to one
  // counter (the write's cost is annotated per dispatch, record_write).
  histogram_.set_cost({.read_bytes = 16, .written_bytes = 4, .flops = 0, .flops_known = true});
}

void LabelWrite::record_write(gpu::CommandStream& s, gpu::Buffer& surfels, std::uint32_t surfel_count,
                              const gpu::Buffer& depth, const gpu::Buffer& frame_labels,
                              const glm::mat4& world_to_camera, glm::vec4 intrinsics, ImageSize size,
                              std::uint32_t label_capacity) const {
  if (surfel_count == 0) return;
  surfels.check_range(0, std::size_t{surfel_count} * sizeof(shader::Surfel), "segment/label_write surfels");
  depth.check_range(0, size.pixels() * 4, "segment/label_write depth");
  frame_labels.check_range(0, size.pixels() * 4, "segment/label_write frame labels");
  const shader::LabelWriteParams p{.world_to_camera = world_to_camera,
                                   .intrinsics = intrinsics,
                                   .width = size.width,
                                   .height = size.height,
                                   .surfel_count = surfel_count,
                                   .max_confidence = max_confidence_,
                                   .label_capacity = label_capacity,
                                   .depth_tol_abs = visibility_.abs,
                                   .depth_tol_rel = visibility_.rel,
                                   .pad0 = 0u};
  constexpr VkFormat kRows = VK_FORMAT_R32G32B32A32_UINT, kWords = VK_FORMAT_R32_UINT;
  // The largest view: the surfel buffer as rows of 16 bytes, or the frame's words.
  const auto& k = write_.kernel(write_.reads_texels(std::max(surfels.bytes() / 16, size.pixels())));
  // Per surfel: its position and label row, the depth and frame label at its projection, and
  // (where they change) its two label words.
  s.annotate({.read_bytes = double(surfel_count) * (sizeof(shader::Surfel) + 8.0),
              .written_bytes = double(surfel_count) * 16,
              .flops = double(surfel_count) * 40,
              .flops_known = true});
  s.dispatch(k,
             {gpu::reads_writes(surfels), gpu::reads_rows(depth, kWords, 0, size.pixels() * 4),
              gpu::reads_rows(frame_labels, kWords, 0, size.pixels() * 4), gpu::reads_rows(surfels, kRows)},
             p, k.groups_for(surfel_count));
}

void LabelWrite::record_histogram(gpu::CommandStream& s, gpu::Buffer& surfels, std::uint32_t surfel_count,
                                  const gpu::Buffer& resolve, gpu::Buffer& holders, std::uint32_t label_capacity) const {
  holders.check_range(0, std::size_t{label_capacity} * 4, "segment/label_histogram output");
  resolve.check_range(0, std::size_t{label_capacity} * 4, "segment/label_histogram resolve table");
  s.fill(holders, 0, 0, std::size_t{label_capacity} * 4);
  if (surfel_count == 0) return;
  const shader::LabelHistogramParams p{
      .surfel_count = surfel_count, .label_capacity = label_capacity, .pad0 = 0u, .pad1 = 0u};
  s.dispatch(histogram_, {gpu::reads_writes(surfels), gpu::reads_writes(holders), gpu::reads(resolve)}, p,
             histogram_.groups_for(surfel_count));
}

void label_write_cpu(std::span<shader::Surfel> surfels, std::span<const std::uint32_t> depth,
                     std::span<const std::uint32_t> frame_labels, const glm::mat4& world_to_camera,
                     glm::vec4 intrinsics, ImageSize size, std::uint32_t label_capacity,
                     std::uint32_t max_confidence, slam::DepthTolerance visibility) {
  for (std::uint32_t s = 0; s < surfels.size(); ++s) {
    auto& surfel = surfels[s];
    const glm::vec3 q = glm::vec3(world_to_camera * glm::vec4(glm::vec3(surfel.pos_conf), 1.0f));
    if (q.z <= 0.0f) continue;
    const glm::vec2 uv = shader::project(intrinsics, q);
    const int x = static_cast<int>(std::floor(uv.x + 0.5f)), y = static_cast<int>(std::floor(uv.y + 0.5f));
    if (x < 0 || y < 0 || x >= static_cast<int>(size.width) || y >= static_cast<int>(size.height)) continue;
    const std::size_t i = std::size_t(y) * size.width + x;
    if (!shader::visible_at(q.z, depth[i], visibility.abs, visibility.rel)) continue;
    std::uint32_t seen = frame_labels[i];
    if (seen >= label_capacity) seen = SEMAP_NO_LABEL;
    const std::uint32_t held = shader::surfel_label_decode(surfel.label_created.x);
    if (seen == SEMAP_NO_LABEL && shader::label_may_borrow(held, surfel.label_created.z)) {
      int best = 1 << 30;
      for (int dy = -SEMAP_LABEL_FILL_RADIUS; dy <= SEMAP_LABEL_FILL_RADIUS; ++dy)
        for (int dx = -SEMAP_LABEL_FILL_RADIUS; dx <= SEMAP_LABEL_FILL_RADIUS; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= int(size.width) || ny >= int(size.height) || dx * dx + dy * dy >= best) continue;
          const std::size_t j = std::size_t(ny) * size.width + nx;
          const std::uint32_t l = frame_labels[j];
          if (l >= label_capacity || !shader::on_rendered_surface(q.z, depth[j], visibility.abs, visibility.rel)) continue;
          best = dx * dx + dy * dy;
          seen = l;
        }
    }
    const glm::uvec2 next = shader::label_observe(held, surfel.label_created.z, seen, max_confidence);
    surfel.label_created.x = shader::surfel_label_encode(next.x);
    surfel.label_created.z = next.y;
  }
}

std::vector<std::uint32_t> label_histogram_cpu(std::span<shader::Surfel> surfels, std::span<const std::uint32_t> resolve,
                                               std::uint32_t label_capacity) {
  if (resolve.size() < label_capacity)
    throw std::invalid_argument("label_histogram_cpu: the resolve table has fewer than " +
                                std::to_string(label_capacity) + " entries");
  std::vector<std::uint32_t> holders(label_capacity, 0);
  for (auto& s : surfels) {
    std::uint32_t l = shader::surfel_label_decode(s.label_created.x);
    if (l >= label_capacity) continue;
    if (const std::uint32_t root = resolve[l]; root != l && root < label_capacity) {
      s.label_created.x = shader::surfel_label_encode(root);
      l = root;
    }
    ++holders[l];
  }
  return holders;
}

}  // namespace semap::segment
