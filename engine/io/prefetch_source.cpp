#include "io/prefetch_source.hpp"

namespace semap::io {

void WarningRelay::post(const std::string& message) {
  std::unique_lock lock(mutex_);
  if (deferred_) {
    pending_.push_back(message);
    return;
  }
  lock.unlock();
  sink_(message);
}

void WarningRelay::defer() {
  std::lock_guard lock(mutex_);
  deferred_ = true;
}

void WarningRelay::deliver() {
  std::vector<std::string> messages;
  {
    std::lock_guard lock(mutex_);
    messages.swap(pending_);
  }
  for (const auto& m : messages) sink_(m);
}

PrefetchingSource::PrefetchingSource(std::unique_ptr<FrameSource> inner, std::shared_ptr<WarningRelay> relay)
    : inner_(std::move(inner)), relay_(std::move(relay)), intrinsics_(inner_->intrinsics()),
      description_(inner_->description()), depth_registered_(inner_->depth_registered()), total_(inner_->size()) {
  relay_->defer();
  start();
}

PrefetchingSource::~PrefetchingSource() {
  if (ahead_.valid()) ahead_.wait();  // the background read uses inner_
}

void PrefetchingSource::start() {
  ahead_ = std::async(std::launch::async, [this] { return inner_->next(); });
}

std::optional<Frame> PrefetchingSource::next() {
  if (!ahead_.valid()) return std::nullopt;  // at the end, or after an error
  std::optional<Frame> f;
  try {
    f = ahead_.get();
  } catch (...) {
    // As without prefetching, the failed frame is used up and the next call reads the one after.
    relay_->deliver();
    ++delivered_;
    start();
    throw;
  }
  relay_->deliver();  // the warnings of exactly this frame: the next read has not started
  if (f) {
    ++delivered_;
    start();
  }
  return f;
}

std::optional<std::size_t> PrefetchingSource::size() const {
  if (!total_) return std::nullopt;
  return *total_ - std::min(*total_, delivered_);
}

std::unique_ptr<FrameSource> with_prefetch(
    const SourceOptions& options, const std::function<std::unique_ptr<FrameSource>(const SourceOptions&)>& open) {
  auto relay = std::make_shared<WarningRelay>([sink = options.on_warning](const std::string& m) {
    if (sink) sink(m);
    else warn(SourceOptions{}, m);  // stderr
  });
  SourceOptions relayed = options;
  relayed.on_warning = [relay](const std::string& m) { relay->post(m); };
  return std::make_unique<PrefetchingSource>(open(relayed), relay);
}

}  // namespace semap::io
