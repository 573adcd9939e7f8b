#include "pipeline/pipeline.hpp"

#include "base/classes.hpp"

#include <chrono>
#include <stdexcept>

namespace semap::pipeline {
namespace {

glm::vec4 as_vec4(const io::Intrinsics& k) { return {k.fx, k.fy, k.cx, k.cy}; }

std::size_t choose_cnn_queue(const gpu::Context& ctx, bool separate) {
  return separate && ctx.queues().size() > 1 ? 1 : 0;
}

// SLAM draws the label view the segment-wise fusion renders (every confidence, its discs) in the
// pass that draws its model maps at the same pose (slam::SlamConfig::label_view_footprint_px).
slam::SlamConfig with_label_view(slam::SlamConfig slam, const PipelineConfig& config) {
  const SemanticConfig& semantic = config.semantic;
  const auto mode = semantic.fusion.mode;
  if (config.share_label_view && slam.label_view_footprint_px < 0.0f &&
      (mode == semantic::FusionMode::segment || mode == semantic::FusionMode::geometric)) {
    slam.label_view_footprint_px = semantic.fusion.render_footprint_px;
    slam.label_view_min_conf = 0.0f;
  }
  return slam;
}

// The semantic stages' medians leave out the same warm-up frames as SLAM's and the CNN's.
SemanticConfig with_warmup(SemanticConfig semantic, const slam::SlamConfig& slam) {
  semantic.warmup_frames = slam.warmup_frames;
  return semantic;
}

}  // namespace

Pipeline::Pipeline(gpu::Context& ctx, const io::Intrinsics& k, PipelineConfig config,
                   const Eigen::Isometry3d& initial_pose)
    : size_{static_cast<std::uint32_t>(k.width), static_cast<std::uint32_t>(k.height)},
      intrinsics_(as_vec4(k)),
      slam_(ctx, size_, intrinsics_, with_label_view(config.slam, config), initial_pose),
      network_(ctx, cnn::load_model(config.model)),
      semantic_(ctx, size_, intrinsics_, network_.model().output_shape().c, config.slam.map.capacity,
                with_warmup(config.semantic, config.slam)),
      cnn_queue_(choose_cnn_queue(ctx, config.separate_queues)),
      cnn_stream_(ctx, cnn_queue_),
      cnn_timeline_(ctx),
      cnn_stats_(config.slam.warmup_frames) {
  const auto in = network_.model().input_shape();
  const auto out = network_.model().output_shape();
  if (in.w != size_.width || in.h != size_.height)
    throw std::invalid_argument("pipeline: the network takes " + std::to_string(in.w) + "x" + std::to_string(in.h) +
                                " images, the sequence is processed at " + std::to_string(size_.width) + "x" +
                                std::to_string(size_.height));
  if (out.c != std::uint32_t(class_count) || out.w * config.semantic.fusion.cell != size_.width ||
      out.h * config.semantic.fusion.cell != size_.height)
    throw std::invalid_argument("pipeline: the network's output (" + std::to_string(out.c) + " x " +
                                std::to_string(out.w) + "x" + std::to_string(out.h) + ") is not " +
                                std::to_string(class_count) + " classes at 1/" +
                                std::to_string(config.semantic.fusion.cell) + " of the image");
}

FrameReport Pipeline::process(const io::Frame& frame, const std::optional<Eigen::Isometry3d>& known_pose,
                              const NetworkOutput* given) {
  if (frame.rgb.cols != int(size_.width) || frame.rgb.rows != int(size_.height) || frame.rgb.type() != CV_8UC3 ||
      frame.depth.cols != int(size_.width) || frame.depth.rows != int(size_.height) || frame.depth.type() != CV_32FC1)
    throw FrameRejected("pipeline: frame '" + frame.name + "' is not " + std::to_string(size_.width) + "x" +
                                std::to_string(size_.height) + " RGB8 + float depth");
  const cnn::TensorView prob = network_.output();
  if (given && (given->prob.size() * sizeof(float) != prob.bytes || given->labels.size() != network_.labels().size()))
    throw std::invalid_argument("pipeline: frame '" + frame.name + "': the given network output has " +
                                std::to_string(given->prob.size()) + " probabilities and " +
                                std::to_string(given->labels.size()) + " cell labels, the network " +
                                std::to_string(prob.bytes / sizeof(float)) + " and " +
                                std::to_string(network_.labels().size()));
  const auto t0 = std::chrono::steady_clock::now();
  // CNN first: on a second queue it runs while SLAM works (paper Fig. 2, the concurrent branch).
  const cv::Mat rgb = frame.rgb.isContinuous() ? frame.rgb : frame.rgb.clone();
  if (given) {
    prob.buffer->write(std::as_bytes(std::span(given->prob)), prob.offset);
    network_.labels().upload(given->labels);
    cnn_stream_.begin();  // nothing to run; its submission still signals the output as ready
  } else {
    network_.rgb8().write(std::span(reinterpret_cast<const std::byte*>(rgb.data), rgb.total() * 3));
    cnn_stream_.begin();
    cnn_stream_.begin_stage("cnn");
    network_.record_from_rgb8(cnn_stream_);
    cnn_stream_.end_stage();
  }
  const gpu::TimelinePoint cnn_done{&cnn_timeline_, ++cnn_frames_};
  cnn_stream_.submit({}, std::span(&cnn_done, 1));

  const cv::Mat depth = frame.depth.isContinuous() ? frame.depth : frame.depth.clone();
  const std::span<const float> depth_m(depth.ptr<float>(), depth.total());
  const auto rgba = slam::pack_rgba({rgb.data, rgb.total() * 3});
  const auto result = slam_.process(depth_m, rgba, known_pose, frame.timestamp);

  semantic_.process(slam_.preprocess().level(0), network_.output(), network_.labels(), slam_.map(),
                    glm::inverse(slam::to_glm(result.pose)), result.fused, cnn_done,
                    result.fused ? slam_.label_view() : nullptr);
  cnn_stream_.wait();  // long done by now (the semantic stage waited for it): its timings
  cnn_stats_.add_frame(cnn_stream_.timings());

  FrameReport report;
  report.frame = frame.index;
  report.pose = result.pose;
  report.tracked = result.tracked;
  report.recovered = result.recovered;
  report.fused = result.fused;
  report.tracking_failure = result.tracking.failure;
  report.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  reports_.push_back(report);
  return report;
}

NetworkOutput Pipeline::network_output() {
  const cnn::TensorView prob = network_.output();
  NetworkOutput out{std::vector<float>(prob.bytes / sizeof(float)), network_.labels().download()};
  prob.buffer->read(std::as_writable_bytes(std::span(out.prob)), prob.offset);
  return out;
}

std::vector<std::uint8_t> Pipeline::class_map(const Eigen::Isometry3d& camera_to_world) {
  return semantic_.class_map(slam_.map(), glm::inverse(slam::to_glm(camera_to_world)));
}

semantic::ClassView Pipeline::frame_view(const Eigen::Isometry3d& camera_to_world) {
  return semantic_.frame_view(slam_.map(), glm::inverse(slam::to_glm(camera_to_world)));
}

std::vector<std::uint32_t> Pipeline::label_map(const Eigen::Isometry3d& camera_to_world) {
  return semantic_.label_map(slam_.map(), glm::inverse(slam::to_glm(camera_to_world)));
}

std::map<std::string, double> Pipeline::stage_medians() const {
  auto all = slam_.stage_statistics().medians_ms();
  for (const auto& [name, ms] : cnn_stats_.medians_ms()) all[name] = ms;
  for (const auto& [name, ms] : semantic_.stage_statistics().medians_ms()) all[name] = ms;
  return all;
}

std::map<std::string, double> Pipeline::last_stage_ms() const {
  auto all = slam_.stage_statistics().last_frame_ms();
  for (const auto& [name, ms] : cnn_stats_.last_frame_ms()) all[name] = ms;
  for (const auto& [name, ms] : semantic_.stage_statistics().last_frame_ms()) all[name] = ms;
  return all;
}

}  // namespace semap::pipeline
