#include "semantic/semantic_render.hpp"

#include <algorithm>

namespace semap::shader {
#include "common/label.glsl"
}

namespace semap::semantic {

SemanticRender::SemanticRender(gpu::Context& ctx, bool texel_reads)
    : label_map_(ctx, kernels::semantic_label_map_texels, kernels::semantic_label_map, gpu::image_workgroup(ctx),
                 texel_reads ? gpu::MapReads::automatic : gpu::MapReads::storage),
      class_map_(ctx, kernels::semantic_class_map, gpu::image_workgroup(ctx)) {}

void SemanticRender::record_label_map(gpu::CommandStream& s, const gpu::Buffer& index, const gpu::Buffer& surfels,
                                      const gpu::Buffer& resolve, gpu::Buffer& label_map, ImageSize size,
                                      std::uint32_t label_capacity) const {
  index.check_range(0, size.pixels() * 4, "semantic/label_map index");
  resolve.check_range(0, std::size_t{label_capacity} * 4, "semantic/label_map resolve");
  label_map.check_range(0, size.pixels() * 4, "semantic/label_map output");
  const shader::LabelRenderParams p{.width = size.width,
                                    .height = size.height,
                                    .classes = 0u,
                                    .label_capacity = label_capacity};
  // Per pixel: its surfel id, that surfel's label word and the label's resolve entry; L written.
  // (The surfels and the resolve table are bound whole: their ranges are not what a frame reads.)
  const double px = double(size.pixels());
  s.annotate({.read_bytes = px * 12, .written_bytes = px * 4, .flops = 0, .flops_known = true});
  constexpr VkFormat kRows = VK_FORMAT_R32G32B32A32_UINT, kWords = VK_FORMAT_R32_UINT;
  // The largest view: the surfel buffer as rows of 16 bytes, or the index or resolve words.
  const auto& k = label_map_.kernel(
      label_map_.reads_texels(std::max({surfels.bytes() / 16, size.pixels(), std::size_t{label_capacity}})));
  s.dispatch(k,
             {gpu::reads_rows(index, kWords, 0, size.pixels() * 4), gpu::reads_rows(surfels, kRows),
              gpu::reads_rows(resolve, kWords, 0, std::size_t{label_capacity} * 4), gpu::writes(label_map)},
             p, k.groups_for(size.width, size.height));
}

void SemanticRender::record_class_map(gpu::CommandStream& s, const gpu::Buffer& label_map, LabelProbabilities& t,
                                      gpu::Buffer& classes, gpu::Buffer& class_prob, ImageSize size) const {
  label_map.check_range(0, size.pixels() * 4, "semantic/class_map labels");
  classes.check_range(0, size.pixels() * 4, "semantic/class_map classes");
  class_prob.check_range(0, size.pixels() * 4, "semantic/class_map probabilities");
  const shader::LabelRenderParams p{.width = size.width,
                                    .height = size.height,
                                    .classes = t.classes(),
                                    .label_capacity = t.capacity()};
  // Per pixel: its label, that label's Γ and N probabilities; class and probability written.
  const double px = double(size.pixels()), n = t.classes();
  s.annotate({.read_bytes = px * (8 + 4 * n), .written_bytes = px * 8, .flops = px * n, .flops_known = true});
  s.dispatch(class_map_,
             {gpu::reads(label_map), gpu::reads(t.probabilities()), gpu::reads(t.confidence()), gpu::writes(classes),
              gpu::writes(class_prob)},
             p, class_map_.groups_for(size.width, size.height));
}

std::vector<std::uint32_t> label_map_cpu(std::span<const std::uint32_t> index, std::span<const shader::Surfel> surfels,
                                         std::span<const std::uint32_t> resolve) {
  std::vector<std::uint32_t> out(index.size(), kNoLabel);
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] == 0xFFFFFFFFu) continue;
    const std::uint32_t l = shader::surfel_label_decode(surfels[index[i]].label_created.x);
    if (l < resolve.size()) out[i] = resolve[l];
  }
  return out;
}

std::pair<std::vector<std::uint32_t>, std::vector<float>> class_map_cpu(std::span<const std::uint32_t> L,
                                                                       std::span<const float> P,
                                                                       std::span<const float> gamma,
                                                                       std::uint32_t classes) {
  std::vector<std::uint32_t> cls(L.size(), 0);
  std::vector<float> prob(L.size(), 0.0f);
  for (std::size_t i = 0; i < L.size(); ++i) {
    const std::uint32_t l = L[i];
    if (l >= gamma.size() || !(gamma[l] > 0.0f)) continue;
    for (std::uint32_t c = 0; c < classes; ++c)
      if (P[l * classes + c] > prob[i]) prob[i] = P[l * classes + c], cls[i] = c;
  }
  return {cls, prob};
}

}  // namespace semap::semantic
