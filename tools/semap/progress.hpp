// The progress line of long commands on stderr: frame, frames per second, ETA, tracking state,
// surfels and labels. On a terminal it is redrawn in place after every frame; otherwise (a log
// file, a pipe) one line is printed every `every` frames. Warnings go through it so that they
// do not run into the line.
#pragma once

#include "pipeline/runner.hpp"

#include <mutex>
#include <string>

namespace semap::cli {

class ProgressLine {
public:
  ProgressLine(std::string command, bool enabled, std::size_t every);
  ~ProgressLine();

  void update(const pipeline::Progress& p);
  void warn(const std::string& message);
  void note(const std::string& message);  // a plain "semap COMMAND: ..." line
  void finish();                          // ends the line on a terminal

private:
  void clear_line();

  std::string command_;
  bool enabled_, tty_;
  std::size_t every_;
  std::string shown_;  // what the terminal shows, to redraw after a warning
  std::mutex mutex_;
};

std::string format_progress(const pipeline::Progress& p);

}  // namespace semap::cli
