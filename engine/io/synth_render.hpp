// CPU renderer for synthetic rooms: a z-buffer rasteriser over the room's polygons (exact
// per-pixel depth from the hit plane), procedural materials, diffuse and specular lighting with a
// cheap contact-darkening term, then the RGB camera and the Kinect-like depth sensor models.
#pragma once

#include "io/frame_source.hpp"
#include "io/synth_noise.hpp"
#include "io/synth_scene.hpp"

namespace semap::io::synth {

struct RenderOptions {
  bool sensor_noise = true;  // false: exact depth and noise-free colour
  KinectModel kinect;
  CameraModel camera;
};

struct RenderedFrame {
  cv::Mat rgb;          // CV_8UC3 RGB
  cv::Mat depth;        // CV_32F metres after the sensor model (0 = no reading)
  cv::Mat clean_depth;  // CV_32F exact depth along the optical axis (0 where nothing was hit)
  cv::Mat labels;       // CV_8U class of the surface hit
  cv::Mat face;         // CV_32S index into room.faces, -1 where nothing was hit
};

// Renders the room from a camera-to-world pose (camera: x right, y down, z forward).
// `frame_seed` drives the per-pixel sensor noise; the same inputs give the same bytes.
RenderedFrame render(const Room& room, const Intrinsics& k, const Eigen::Isometry3d& camera_to_world,
                     std::uint64_t frame_seed, const RenderOptions& options = {});

}  // namespace semap::io::synth
