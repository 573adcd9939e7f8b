// Ctrl-C (SIGINT) and SIGTERM during a long command: the handler only sets a flag, the command
// stops after the current frame, writes its outputs and exits with 128 + the signal (130 for
// SIGINT, 143 for SIGTERM). The handlers are one-shot: a second Ctrl-C ends the process at once.
#pragma once

#include <atomic>

namespace semap::cli {

class StopSignals {
public:
  StopSignals();   // installs the handlers
  ~StopSignals();  // restores the previous ones
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  const std::atomic<bool>& flag() const;
  int signal() const;  // the signal received, 0 if none
};

}  // namespace semap::cli
