#include "io/openni_source.hpp"

#ifdef SEMAP_HAVE_OPENNI2
#include <OpenNI.h>
#endif

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace semap::io {

#ifndef SEMAP_HAVE_OPENNI2

bool have_openni() { return false; }

std::unique_ptr<FrameSource> open_openni(const std::string& uri, const SourceOptions&) {
  throw IoError("openni '" + uri + "': semap was built without OpenNI2 (install libopenni2-dev and reconfigure)");
}


#else

bool have_openni() { return true; }

namespace {

std::string openni_error(const std::string& what) {
  return what + ": " + openni::OpenNI::getExtendedError();
}

// The mode closest to 640x480 at 30 Hz among those in the wanted pixel formats.
bool choose_mode(openni::VideoStream& stream, std::initializer_list<openni::PixelFormat> formats) {
  const openni::SensorInfo& info = stream.getSensorInfo();
  const auto& modes = info.getSupportedVideoModes();
  int best = -1, best_cost = 1 << 30;
  for (int i = 0; i < modes.getSize(); ++i) {
    const auto& m = modes[i];
    int rank = 0;
    bool ok = false;
    for (const auto f : formats) {
      if (m.getPixelFormat() == f) ok = true;
      if (!ok) ++rank;
    }
    if (!ok) continue;
    const int cost = rank * 100000 + std::abs(m.getResolutionX() - 640) + std::abs(m.getResolutionY() - 480) +
                     10 * std::abs(m.getFps() - 30);
    if (cost < best_cost) best = i, best_cost = cost;
  }
  if (best < 0) return false;
  return stream.setVideoMode(modes[best]) == openni::STATUS_OK;
}

class OpenNiSource : public FrameSource {
public:
  OpenNiSource(const std::string& uri, const SourceOptions& options) : options_(options), uri_(uri) {
    initialise_once();
    try {
      open();
    } catch (...) {
      close();
      throw;
    }
  }
  ~OpenNiSource() override { close(); }

  std::optional<Frame> next() override {
    if (options_.max_frames > 0 && delivered_ >= options_.max_frames) return std::nullopt;
    if (total_ && position_ >= *total_) return std::nullopt;
    while (position_ < options_.start) {
      if (!read()) return std::nullopt;
      ++position_;
    }
    if (!read()) return std::nullopt;
    Frame f = convert();
    ++position_, ++delivered_;
    return f;
  }
  const Intrinsics& intrinsics() const override { return intrinsics_; }
  std::optional<std::size_t> size() const override {
    if (!total_) return std::nullopt;
    std::size_t left = *total_ > std::max(position_, options_.start) ? *total_ - std::max(position_, options_.start) : 0;
    if (options_.max_frames > 0) left = std::min(left, options_.max_frames - delivered_);
    return left;
  }
  std::string description() const override { return description_; }
  bool depth_registered() const override { return options_.depth_registered.value_or(registered_); }

private:
  void open() {
    const char* target = uri_.empty() ? openni::ANY_DEVICE : uri_.c_str();
    if (uri_.empty()) {
      openni::Array<openni::DeviceInfo> devices;
      openni::OpenNI::enumerateDevices(&devices);
      if (devices.getSize() == 0) throw IoError("openni: no OpenNI2 device found (none connected, or no driver for it)");
    }
    if (device_.open(target) != openni::STATUS_OK)
      throw IoError(openni_error("openni: cannot open '" + (uri_.empty() ? std::string("first device") : uri_) + "'"));
    if (!device_.hasSensor(openni::SENSOR_DEPTH)) throw IoError("openni '" + uri_ + "': the device has no depth sensor");
    if (!device_.hasSensor(openni::SENSOR_COLOR)) throw IoError("openni '" + uri_ + "': the device has no colour sensor");
    if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK ||
        colour_.create(device_, openni::SENSOR_COLOR) != openni::STATUS_OK)
      throw IoError(openni_error("openni '" + uri_ + "': cannot create the streams"));
    if (!device_.isFile()) {
      choose_mode(depth_, {openni::PIXEL_FORMAT_DEPTH_1_MM, openni::PIXEL_FORMAT_DEPTH_100_UM});
      choose_mode(colour_, {openni::PIXEL_FORMAT_RGB888});
      if (device_.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR)) {
        registered_ = device_.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) == openni::STATUS_OK;
      }
      device_.setDepthColorSyncEnabled(true);
    } else if (auto* playback = device_.getPlaybackControl()) {
      // A recording keeps the registration mode it was made with.
      registered_ = device_.getImageRegistrationMode() == openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR;
      // Played at the recorded rate. Frame-by-frame mode (speed -1) was tried: waiting on the
      // streams never returned and reading them in a fixed order blocked (libopenni2 2.2.0.33,
      // recordings of the Dummy device). Playback is untested: see openni_source.hpp.
      playback->setSpeed(1.0f);
      playback->setRepeatEnabled(false);
      total_ = std::size_t(std::max(0, std::min(playback->getNumberOfFrames(depth_), playback->getNumberOfFrames(colour_))));
    }
    if (depth_.start() != openni::STATUS_OK || colour_.start() != openni::STATUS_OK)
      throw IoError(openni_error("openni '" + uri_ + "': cannot start the streams"));
    const openni::VideoMode mode = colour_.getVideoMode();
    const int w = mode.getResolutionX(), h = mode.getResolutionY();
    const float hfov = colour_.getHorizontalFieldOfView(), vfov = colour_.getVerticalFieldOfView();
    Intrinsics native{float(w) / (2.0f * std::tan(0.5f * hfov)), float(h) / (2.0f * std::tan(0.5f * vfov)),
                      0.5f * float(w) - 0.5f, 0.5f * float(h) - 0.5f, w, h};
    if (!(native.fx > 0.0f && std::isfinite(native.fx))) native.fx = 525.0f * float(w) / 640.0f;
    if (!(native.fy > 0.0f && std::isfinite(native.fy))) native.fy = native.fx;
    factor_ = resample_factor(w, h, options_.width, options_.height, "openni '" + uri_ + "'");
    intrinsics_ = scale_intrinsics(native, factor_);
    const openni::DeviceInfo& info = device_.getDeviceInfo();
    description_ = std::string("OpenNI2 ") + (device_.isFile() ? "recording " : "device ") + info.getName() + " (" +
                   info.getUri() + ", " + std::to_string(w) + "x" + std::to_string(h) +
                   (registered_ ? ", depth registered to colour" : ", depth not registered") + ")";
  }

  // One frame of each stream, taken in the order they arrive. A live device that stays silent is
  // an error; a recording that does is at its end.
  bool read() {
    bool have_depth = false, have_colour = false;
    openni::VideoStream* streams[] = {&depth_, &colour_};
    const int timeout_ms = device_.isFile() ? 500 : 3000;
    while (!have_depth || !have_colour) {
      int ready = -1;
      if (openni::OpenNI::waitForAnyStream(streams, 2, &ready, timeout_ms) != openni::STATUS_OK || ready < 0) {
        if (device_.isFile()) return false;
        throw IoError("openni '" + uri_ + "': no frame within " + std::to_string(timeout_ms) + " ms (frame " +
                      std::to_string(position_) + ")");
      }
      openni::VideoFrameRef& frame = ready == 0 ? depth_frame_ : colour_frame_;
      if (streams[ready]->readFrame(&frame) != openni::STATUS_OK || !frame.isValid()) return false;
      (ready == 0 ? have_depth : have_colour) = true;
    }
    return true;
  }

  Frame convert() {
    const std::string frame = "openni frame " + std::to_string(position_);
    Frame f;
    f.index = position_;
    f.timestamp = double(depth_frame_.getTimestamp()) * 1e-6;
    f.colour_timestamp = double(colour_frame_.getTimestamp()) * 1e-6;
    f.name = frame;
    if (colour_frame_.getVideoMode().getPixelFormat() != openni::PIXEL_FORMAT_RGB888)
      throw IoError(frame + ": colour pixel format " + std::to_string(int(colour_frame_.getVideoMode().getPixelFormat())) +
                    " is not RGB888");
    const cv::Mat rgb(colour_frame_.getHeight(), colour_frame_.getWidth(), CV_8UC3,
                      const_cast<void*>(colour_frame_.getData()), std::size_t(colour_frame_.getStrideInBytes()));
    const auto format = depth_frame_.getVideoMode().getPixelFormat();
    if (format != openni::PIXEL_FORMAT_DEPTH_1_MM && format != openni::PIXEL_FORMAT_DEPTH_100_UM)
      throw IoError(frame + ": depth pixel format " + std::to_string(int(format)) + " is not millimetres");
    const cv::Mat raw(depth_frame_.getHeight(), depth_frame_.getWidth(), CV_16UC1,
                      const_cast<void*>(depth_frame_.getData()), std::size_t(depth_frame_.getStrideInBytes()));
    cv::Mat depth = decode_scaled_depth(raw, format == openni::PIXEL_FORMAT_DEPTH_1_MM ? 1000.0 : 10000.0, {0});
    if (depth.size() != rgb.size()) {  // registered depth at another resolution: sample it on the colour grid
      cv::Mat resized;
      cv::resize(depth, resized, rgb.size(), 0, 0, cv::INTER_NEAREST);
      depth = resized;
    }
    if (rgb.cols != intrinsics_.width * factor_ || rgb.rows != intrinsics_.height * factor_)
      throw IoError(frame + ": colour is " + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) +
                    ", the stream said " + std::to_string(intrinsics_.width * factor_) + "x" +
                    std::to_string(intrinsics_.height * factor_));
    if (cv::countNonZero(depth) == 0) warn(options_, frame + ": depth has no valid pixel");
    f.rgb = downsample_rgb(rgb, factor_).clone();
    f.depth = downsample_depth(depth, factor_).clone();
    return f;
  }

  void close() {
    depth_frame_.release();
    colour_frame_.release();
    if (depth_.isValid()) depth_.stop(), depth_.destroy();
    if (colour_.isValid()) colour_.stop(), colour_.destroy();
    if (device_.isValid()) device_.close();
  }

  // OpenNI stays initialised until the process ends. Workaround: OpenNI::shutdown() destroys
  // every loaded driver, and Debian's PS1080 driver (loaded beside DummyDevice even with no
  // PrimeSense device) crashes in its teardown (a segfault in a driver thread while
  // oniDriverDestroy joins it; libopenni2 2.2.0.33, seen on every run here). Never calling
  // shutdown keeps that path out of semap's own teardown; the OS reclaims the rest at exit.
  static void initialise_once() {
    static const openni::Status status = openni::OpenNI::initialize();
    if (status != openni::STATUS_OK) throw IoError(openni_error("OpenNI2 initialisation failed"));
  }

  SourceOptions options_;
  std::string uri_, description_;
  bool registered_ = false;
  openni::Device device_;
  openni::VideoStream depth_, colour_;
  openni::VideoFrameRef depth_frame_, colour_frame_;
  Intrinsics intrinsics_{};
  int factor_ = 1;
  std::optional<std::size_t> total_;
  std::size_t position_ = 0, delivered_ = 0;
};

}  // namespace

std::unique_ptr<FrameSource> open_openni(const std::string& uri, const SourceOptions& options) {
  return std::make_unique<OpenNiSource>(uri, options);
}

#endif

}  // namespace semap::io
