// Pictures of the labelled map from any pose, as PNG files: classes in the DESIGN.md palette
// (`semantic_<name>.png`, optionally with a class legend), segment labels in hashed colours
// (`segments_<name>.png`) and the surfels' own colour (`colour_<name>.png`), from one rendering
// at a whole multiple of the pipeline's image size; the picture of one frame beside what the
// network and the map made of it (`frame_<name>.png`); and the pose of the overview picture
// (export/overview_pose.hpp) for a run's trajectory and map.
#pragma once

#include "export/output_file.hpp"
#include "export/picture.hpp"

#include "pipeline/pipeline.hpp"

#include <opencv2/core.hpp>

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace semap::pipeline {

struct MapViewOptions {
  std::uint32_t scale = 1;  // render at scale × the pipeline's image size, same field of view
  bool legend = false;      // a class legend under the semantic picture
};

// The smallest whole scale at which a picture of this size is at least 960 pixels wide: what the
// results' final and overview pictures use, so that a 320×240 run gives 960×720 pictures.
std::uint32_t readable_scale(ImageSize size);

// The map seen from camera_to_world: each pixel's class and segment label from the surfel that
// wins it (as the map's own label and class renderings decide, here on the host from the
// downloaded `semantics`), and the surfels' colour. One rendering for the three.
struct MapPictures {
  exporter::RgbImage semantic, segments, colour;
};
MapPictures render_map_pictures(Pipeline& pipeline, const semantic::SurfelSemantics& semantics,
                                const Eigen::Isometry3d& camera_to_world, const MapViewOptions& options = {});

// Writes the three pictures into the folder's `subfolder` ("" for the folder itself, e.g.
// "views"), each atomically; returns the files written.
std::vector<std::filesystem::path> write_map_views(exporter::OutputFolder& folder, const std::string& subfolder,
                                                   const std::string& name, Pipeline& pipeline,
                                                   const semantic::SurfelSemantics& semantics,
                                                   const Eigen::Isometry3d& camera_to_world,
                                                   const MapViewOptions& options = {});

// The frame just processed (rgb: its colour image, CV_8UC3 RGB at the pipeline's size; pose: its
// pose) as three panels enlarged ×2: the input, the network's classes, and the map's view of the
// frame (semantic/class_view.hpp), where pixels the network filled for lack of a surface are
// dimmed; with a class legend under them when `legend` (the frame pictures of views/ have none,
// so that a sheet of them can be stacked: tools/plots/frame_sheet.py takes frame_final.png's).
// Whether rgb is a colour image frame_labels_picture takes: CV_8UC3 at the pipeline's size.
bool is_frame_colour(const cv::Mat& rgb, ImageSize size);
exporter::RgbImage frame_labels_picture(Pipeline& pipeline, const cv::Mat& rgb, const Eigen::Isometry3d& pose,
                                        bool legend = true);
std::filesystem::path write_frame_labels(exporter::OutputFolder& folder, const std::string& subfolder,
                                         const std::string& name, Pipeline& pipeline, const cv::Mat& rgb,
                                         const Eigen::Isometry3d& pose, bool legend = true);

// The overview camera for these camera poses and surfels, with the pipeline's intrinsics and far plane.
Eigen::Isometry3d overview_pose(const Pipeline& pipeline, std::span<const Eigen::Isometry3d> poses,
                                std::span<const slam::Surfel> surfels);

}  // namespace semap::pipeline
