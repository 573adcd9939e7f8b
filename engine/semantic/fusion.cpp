#include "semantic/fusion.hpp"

#include "semantic/frame_only_fusion.hpp"
#include "semantic/per_surfel_fusion.hpp"
#include "semantic/segment_wise_fusion.hpp"

#include <stdexcept>
#include <string>

namespace semap::semantic {

FusionMode parse_mode(std::string_view name) {
  if (name == "segment") return FusionMode::segment;
  if (name == "geometric") return FusionMode::geometric;
  if (name == "surfel") return FusionMode::surfel;
  if (name == "frame") return FusionMode::frame;
  throw std::invalid_argument("unknown semantic mode '" + std::string(name) + "' (segment, geometric, surfel or frame)");
}

const char* mode_name(FusionMode mode) {
  switch (mode) {
    case FusionMode::segment: return "segment";
    case FusionMode::geometric: return "geometric";
    case FusionMode::surfel: return "surfel";
    case FusionMode::frame: return "frame";
  }
  return "?";
}

SurfelSemantics unlabelled_surfels(slam::SurfelMap& map) {
  SurfelSemantics out;
  out.surfels = map.download();
  const std::size_t count = out.surfels.size();
  out.labels.assign(count, segment::LabelTable::kNone);
  out.classes.assign(count, 0);
  out.confidence.assign(count, 0.0f);
  return out;
}

std::vector<std::uint32_t> no_labels(ImageSize size) {
  return std::vector<std::uint32_t>(size.pixels(), segment::LabelTable::kNone);
}

std::unique_ptr<MapFusion> make_fusion(gpu::Context& ctx, ImageSize size, glm::vec4 intrinsics, std::uint32_t classes,
                                       std::uint32_t surfel_capacity, const FusionConfig& config) {
  if (config.cell == 0 || size.width % config.cell || size.height % config.cell)
    throw std::invalid_argument("semantic fusion: image " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " is not a whole number of " +
                                std::to_string(config.cell) + "-pixel CNN cells");
  switch (config.mode) {
    case FusionMode::segment:
    case FusionMode::geometric: return std::make_unique<SegmentWiseFusion>(ctx, size, intrinsics, classes, config);
    case FusionMode::surfel:
      return std::make_unique<PerSurfelFusion>(ctx, size, intrinsics, classes, surfel_capacity, config);
    case FusionMode::frame: return std::make_unique<FrameOnlyFusion>(ctx, size, config);
  }
  throw std::invalid_argument("semantic fusion: unknown mode");
}

}  // namespace semap::semantic
