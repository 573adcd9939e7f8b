#include "semap/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace semap::cli {

std::string format_progress(const pipeline::Progress& p) {
  char eta[32] = "?";
  if (p.remaining && p.fps > 0) {
    const long s = std::lround(double(*p.remaining) / p.fps);
    std::snprintf(eta, sizeof eta, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else if (p.remaining && *p.remaining == 0) {
    std::snprintf(eta, sizeof eta, "0:00:00");
  }
  char fps[16] = "-";
  if (p.fps > 0) std::snprintf(fps, sizeof fps, "%.2f", p.fps);
  char line[256];
  std::snprintf(line, sizeof line, "frame %zu%s  %s fps  ETA %s  tracking %s (%u failed)  surfels %u  labels %u%s",
                p.frame, p.remaining ? (" (" + std::to_string(*p.remaining) + " left)").c_str() : "", fps, eta,
                p.tracked ? "ok" : "LOST", p.tracking_failures, p.surfels, p.labels,
                p.skipped ? ("  skipped " + std::to_string(p.skipped)).c_str() : "");
  return line;
}

ProgressLine::ProgressLine(std::string command, bool enabled, std::size_t every)
    : command_(std::move(command)), enabled_(enabled), tty_(isatty(STDERR_FILENO) == 1), every_(every) {}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::clear_line() {
  if (tty_ && !shown_.empty()) std::cerr << "\r\x1b[K";
}

void ProgressLine::update(const pipeline::Progress& p) {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  const std::string line = format_progress(p);
  if (tty_) {
    std::cerr << "\r" << line << "\x1b[K" << std::flush;
    shown_ = line;
  } else if (every_ > 0 && (p.processed % every_ == 0 || p.processed == 1)) {
    std::cerr << line << "\n" << std::flush;
  }
}

void ProgressLine::warn(const std::string& message) {
  std::lock_guard lock(mutex_);
  clear_line();
  std::cerr << "semap " << command_ << ": warning: " << message << "\n";
  if (tty_ && !shown_.empty()) std::cerr << shown_ << std::flush;
}

void ProgressLine::note(const std::string& message) {
  std::lock_guard lock(mutex_);
  clear_line();
  std::cerr << "semap " << command_ << ": " << message << "\n";
  if (tty_ && !shown_.empty()) std::cerr << shown_ << std::flush;
}

void ProgressLine::finish() {
  std::lock_guard lock(mutex_);
  if (tty_ && !shown_.empty()) std::cerr << "\n" << std::flush;
  shown_.clear();
}

}  // namespace semap::cli
