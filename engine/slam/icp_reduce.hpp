// Kernel slam/icp_reduce: the normal equations of one Gauss-Newton iteration of frame-to-model
// tracking (point-to-plane ICP + photometric term), reduced on the GPU to 31 floats.
#pragma once

#include "gpu/command_stream.hpp"
#include "gpu/reduce.hpp"
#include "base/image_size.hpp"
#include "slam/slam_params.hpp"
#include "gpu/texel_variants.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <span>

namespace semap::slam {

// 21 (JᵀWJ upper) + 6 (JᵀWr) + the ICP term's Σ w r² and count + the photometric term's.
inline constexpr std::uint32_t kIcpRowFloats = 31;

// The frame at one pyramid level (camera-space vertices/normals, intensity) and the model maps
// rendered at the reference pose (model camera space; gradient = (I, dI/dx, dI/dy, valid)).
struct IcpFrame {
  const gpu::Buffer& vertices;
  const gpu::Buffer& normals;
  const gpu::Buffer& intensity;
  ImageSize size;
};
struct IcpModel {
  const gpu::Buffer& vertices;
  const gpu::Buffer& normals;
  const gpu::Buffer& gradient;
  const gpu::Buffer& colors;  // rgb, w = the surfel's confidence (read only with conf_full > 0)
  ImageSize size;
};

// The 6×6 system in the twist ξ = (t, ω) (common/tracking.glsl).
struct IcpSystem {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  double error = 0;   // Σ w r² of the ICP term (w its robust weight)
  double inliers = 0; // associated pixels
  double photometric_error = 0;  // Σ w r² of the photometric term (w its robust weight, without λ)
  double photometric_count = 0;  // pixels with a photometric row
};
IcpSystem unpack_icp_system(std::span<const float> sums);
IcpSystem unpack_icp_system(std::span<const double> sums);

class IcpReduce {
public:
  // conf_full > 0: each correspondence weighted by min(1, model confidence / conf_full).
  // dist_ref_depth > 0: the association distance grows with (z / dist_ref_depth)² beyond it.
  // reads: the frame and model maps through texel buffers where they fit the device's texel
  // limit (slam/icp_reduce_texels), else through storage buffers (slam/icp_reduce); or storage
  // buffers always (gpu/texel_variants.hpp).
  // rolling_shutter: each frame point is moved to its pose's time with the camera's motion given
  // to record() (common/tracking.glsl rolling_shutter_point); false: a global shutter, the
  // kernel as without the option.
  explicit IcpReduce(gpu::Context& ctx, float photometric_huber = 0.1f, float conf_full = 0.0f,
                     float dist_ref_depth = 0.0f, std::uint32_t max_groups = 64,
                     gpu::MapReads reads = gpu::MapReads::automatic, bool rolling_shutter = false);
  // Records the reduction (one dispatch); the 31 sums land in out[out_offset_floats ...].
  // motion: the camera's twist over one readout (read only with rolling_shutter), written to a
  // host-visible slot at record time; up to kMotionSlots reductions per submission.
  void record(gpu::CommandStream& s, const IcpFrame& frame, const IcpModel& model, const shader::IcpParams& params,
              gpu::Buffer& out, std::size_t out_offset_floats = 0, const shader::IcpMotion& motion = {});
  static constexpr std::uint32_t kMotionSlots = 16;
  bool rolling_shutter() const { return rolling_shutter_; }
  float photometric_huber() const { return photometric_huber_; }
  float conf_full() const { return conf_full_; }
  float dist_ref_depth() const { return dist_ref_depth_; }
  // Whether a dispatch over these sizes reads through texel buffers (the texel variant).
  bool reads_texels(ImageSize frame, ImageSize model) const;
  // The variant the last record() dispatched: "slam/icp_reduce_texels" or "slam/icp_reduce" ("" before any).
  std::string last_kernel() const { return kernels_.last_kernel(); }

private:
  gpu::TexelVariants<shader::IcpParams> kernels_;
  gpu::Buffer partials_;
  gpu::Buffer groups_done_;  // the kernel's count of finished subgroups (0 between dispatches)
  gpu::Buffer motion_;       // kMotionSlots IcpMotion slots, motion_stride_ bytes apart
  std::size_t motion_stride_ = 0;
  std::uint32_t motion_slot_ = 0;
  bool rolling_shutter_ = false;
  std::uint32_t max_groups_;
  std::uint32_t subgroup_size_;
  float photometric_huber_;
  float conf_full_;
  float dist_ref_depth_;
};

// CPU reference (the same per-pixel functions, summed in double).
struct IcpFrameCpu {
  std::span<const glm::vec4> vertices, normals;
  std::span<const float> intensity;
  ImageSize size;
};
struct IcpModelCpu {
  std::span<const glm::vec4> vertices, normals, gradient;
  std::span<const glm::vec4> colors;  // may be empty when conf_full <= 0
  ImageSize size;
};
// motion: the rolling-shutter correction (IcpReduce's rolling_shutter with that motion); null: none.
std::array<double, kIcpRowFloats> icp_reduce_cpu(const IcpFrameCpu& frame, const IcpModelCpu& model,
                                                 const shader::IcpParams& params, float photometric_huber = 0.1f,
                                                 float conf_full = 0.0f, float dist_ref_depth = 0.0f,
                                                 const shader::IcpMotion* motion = nullptr);

}  // namespace semap::slam
