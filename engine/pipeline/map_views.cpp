#include "pipeline/map_views.hpp"

#include "export/colours.hpp"
#include "export/image.hpp"
#include "export/overview_pose.hpp"

#include <stdexcept>

namespace semap::pipeline {
namespace {

exporter::RgbImage image(ImageSize size, std::vector<std::uint8_t> rgb) {
  return {int(size.width), int(size.height), std::move(rgb)};
}

std::filesystem::path in_subfolder(exporter::OutputFolder& folder, const std::string& subfolder,
                                   const std::string& file) {
  return folder.file(subfolder.empty() ? file : subfolder + "/" + file);
}

}  // namespace

std::uint32_t readable_scale(ImageSize size) {
  if (size.width == 0) return 1;
  return std::max<std::uint32_t>(1, (960 + size.width - 1) / size.width);
}

MapPictures render_map_pictures(Pipeline& pipeline, const semantic::SurfelSemantics& semantics,
                                const Eigen::Isometry3d& camera_to_world, const MapViewOptions& options) {
  if (options.scale < 1 || options.scale > 8)
    throw std::invalid_argument("map pictures: scale " + std::to_string(options.scale) + " outside [1, 8]");
  const float s = float(options.scale);
  const ImageSize size{pipeline.size().width * options.scale, pipeline.size().height * options.scale};
  const glm::vec4 k = pipeline.intrinsics();
  // The same field of view: focal lengths scale, and pixel centres keep their place.
  const glm::vec4 scaled{k.x * s, k.y * s, (k.z + 0.5f) * s - 0.5f, (k.w + 0.5f) * s - 0.5f};
  slam::RenderTarget target(pipeline.slam().context(), size, scaled);
  // Discs capped at 3 px at the camera's size (the colour pictures' cap), the same on screen here.
  MapPictures out;
  out.colour = image(size, pipeline.slam().render_view(camera_to_world, target, 0.0f, 3.0f * s));
  const auto index = target.index.download();
  std::vector<std::uint8_t> classes(index.size(), 0);
  std::vector<std::uint32_t> labels(index.size(), segment::LabelTable::kNone);
  for (std::size_t i = 0; i < index.size(); ++i) {
    const std::uint32_t surfel = index[i];
    if (surfel >= semantics.surfels.size()) continue;  // empty, or a surfel the download did not see
    classes[i] = semantics.classes[surfel];
    labels[i] = semantics.labels[surfel];
  }
  out.semantic = image(size, exporter::colourise_classes(classes));
  if (options.legend) out.semantic = exporter::with_class_legend(out.semantic);
  out.segments = image(size, exporter::colourise_labels(labels, segment::LabelTable::kNone));
  return out;
}

std::vector<std::filesystem::path> write_map_views(exporter::OutputFolder& folder, const std::string& subfolder,
                                                   const std::string& name, Pipeline& pipeline,
                                                   const semantic::SurfelSemantics& semantics,
                                                   const Eigen::Isometry3d& camera_to_world,
                                                   const MapViewOptions& options) {
  const MapPictures pictures = render_map_pictures(pipeline, semantics, camera_to_world, options);
  std::vector<std::filesystem::path> files;
  for (const auto& [kind, picture] : {std::pair{"semantic", &pictures.semantic}, std::pair{"segments", &pictures.segments},
                                      std::pair{"colour", &pictures.colour}}) {
    const auto file = in_subfolder(folder, subfolder, std::string(kind) + "_" + name + ".png");
    exporter::write_rgb_png(file, *picture);
    files.push_back(file);
  }
  return files;
}

bool is_frame_colour(const cv::Mat& rgb, ImageSize size) {
  return rgb.type() == CV_8UC3 && rgb.cols == int(size.width) && rgb.rows == int(size.height);
}

exporter::RgbImage frame_labels_picture(Pipeline& pipeline, const cv::Mat& rgb, const Eigen::Isometry3d& pose,
                                        bool legend) {
  const ImageSize size = pipeline.size();
  if (!is_frame_colour(rgb, size))
    throw std::invalid_argument("frame labels picture: the colour image is not " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " RGB");
  const cv::Mat input = rgb.isContinuous() ? rgb : rgb.clone();
  const semantic::ClassView view = pipeline.frame_view(pose);
  auto map_rgb = exporter::colourise_classes(view.classes);
  // Pixels the network filled where the map has no surface: dimmed, so the map's own stand out.
  for (std::size_t i = 0; i < view.source.size(); ++i)
    if (view.source[i] == semantic::ClassSource::network)
      for (int c = 0; c < 3; ++c) map_rgb[3 * i + c] = std::uint8_t(map_rgb[3 * i + c] * 2 / 5 + 40);
  const exporter::Panel panels[] = {
      {"input", exporter::enlarged(image(size, {input.datastart, input.dataend}), 2)},
      {"network (Low-Res Net)", exporter::enlarged(image(size, exporter::colourise_classes(pipeline.semantic().network_classes())), 2)},
      {"map (dimmed: network, no surface)", exporter::enlarged(image(size, std::move(map_rgb)), 2)}};
  exporter::RgbImage picture = exporter::side_by_side(panels);
  return legend ? exporter::with_class_legend(picture) : picture;
}

std::filesystem::path write_frame_labels(exporter::OutputFolder& folder, const std::string& subfolder,
                                         const std::string& name, Pipeline& pipeline, const cv::Mat& rgb,
                                         const Eigen::Isometry3d& pose, bool legend) {
  const auto file = in_subfolder(folder, subfolder, "frame_" + name + ".png");
  exporter::write_rgb_png(file, frame_labels_picture(pipeline, rgb, pose, legend));
  return file;
}

Eigen::Isometry3d overview_pose(const Pipeline& pipeline, std::span<const Eigen::Isometry3d> poses,
                                std::span<const slam::Surfel> surfels) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(surfels.size());
  for (const auto& s : surfels) points.emplace_back(s.pos_conf.x, s.pos_conf.y, s.pos_conf.z);
  exporter::OverviewCamera camera;
  camera.fy = pipeline.intrinsics().y;
  camera.height = int(pipeline.size().height);
  camera.far_m = pipeline.slam().config().map.far_m;
  return exporter::overview_pose(poses, points, camera);
}

}  // namespace semap::pipeline
