// Reads the next frame in the background while the caller works on the current one, so file
// decoding (JPEG/PNG, resampling) overlaps the GPU pipeline. Frames, errors and warnings arrive
// exactly as without it: an error reading frame i is thrown by the next() that would have
// returned frame i, and warnings are delivered on the caller's thread, each with its frame.
#pragma once

#include "io/frame_source.hpp"

#include <future>
#include <mutex>

namespace semap::io {

// Holds warnings raised on the background thread until the caller's next() delivers them.
class WarningRelay {
public:
  explicit WarningRelay(std::function<void(const std::string&)> sink) : sink_(std::move(sink)) {}
  void post(const std::string& message);  // immediate until defer(), queued after
  void defer();
  void deliver();  // on the caller's thread
private:
  std::function<void(const std::string&)> sink_;
  std::mutex mutex_;
  bool deferred_ = false;
  std::vector<std::string> pending_;
};

class PrefetchingSource : public FrameSource {
public:
  PrefetchingSource(std::unique_ptr<FrameSource> inner, std::shared_ptr<WarningRelay> relay);
  ~PrefetchingSource() override;
  std::optional<Frame> next() override;
  const Intrinsics& intrinsics() const override { return intrinsics_; }
  std::optional<std::size_t> size() const override;
  std::string description() const override { return description_; }
  bool depth_registered() const override { return depth_registered_; }

private:
  void start();
  std::unique_ptr<FrameSource> inner_;
  std::shared_ptr<WarningRelay> relay_;
  Intrinsics intrinsics_;
  std::string description_;
  bool depth_registered_;
  std::optional<std::size_t> total_;
  std::size_t delivered_ = 0;
  std::future<std::optional<Frame>> ahead_;
};

// Wraps what `open` makes: its warnings go through a relay, its frames through a prefetcher.
std::unique_ptr<FrameSource> with_prefetch(
    const SourceOptions& options, const std::function<std::unique_ptr<FrameSource>(const SourceOptions&)>& open);

}  // namespace semap::io
