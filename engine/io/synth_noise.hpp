// Sensor models for synthetic frames. Depth follows a Kinect v1: a range window, no return on
// glass, projector shadows beside foreground edges, dropouts at discontinuities and grazing
// angles, axial noise growing with the square of the distance (Nguyen, Izadi and Lovell 2012,
// sigma_z = 0.0012 + 0.0019 (z - 0.4)^2), and disparity quantised to 1/8 pixel at 640x480.
// Colour gets optical blur, vignetting, exposure changes, shot and read noise.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace semap::io::synth {

struct KinectModel {
  float min_range = 0.4f, max_range = 4.5f;  // metres
  float baseline = 0.075f;                   // projector to IR camera, metres
  float edge_dropout = 0.6f;                 // probability of losing a pixel at a discontinuity
  float speckle_dropout = 0.0005f;           // isolated missing pixels
  float blob_dropout = 0.015f;               // fraction of the image lost in small clustered holes
  float grazing_cos = 0.2f;                  // no return below this |cos| of the incidence angle
  bool quantise = true;
};

struct CameraModel {
  float blur_sigma = 0.6f;   // pixels
  float vignetting = 0.25f;  // brightness loss at the corners
  float read_noise = 0.008f, shot_noise = 0.02f;  // in [0, 1] intensity units
  float exposure_variation = 0.1f;
};

// Per-pixel inputs of the depth model: exact depth, |cos| between the surface normal and the
// viewing ray, and a per-pixel extra dropout probability (materials; 1 = glass). fx is at this
// image's resolution.
cv::Mat kinect_depth(const cv::Mat& clean_depth, const cv::Mat& incidence_cos, const cv::Mat& dropout, float fx,
                     std::uint64_t seed, const KinectModel& model);

// Linear RGB (CV_32FC3, [0, 1]) to 8-bit sRGB with the camera effects.
cv::Mat camera_image(const cv::Mat& linear_rgb, std::uint64_t seed, double exposure, const CameraModel& model,
                     bool noise);

}  // namespace semap::io::synth
