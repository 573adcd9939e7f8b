#include "pipeline/frame_log.hpp"

#include <stdexcept>
#include <unistd.h>

namespace semap::pipeline {

std::uint64_t resident_host_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t size_pages = 0, resident_pages = 0;
  if (!(statm >> size_pages >> resident_pages)) return 0;
  return resident_pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

FrameLog::FrameLog(const std::filesystem::path& file) : file_(file), out_(file) {
  if (!out_) throw std::runtime_error("frame log '" + file.string() + "': cannot create the file");
  out_ << "frame,tracked,surfels,labels,device_bytes,host_rss_bytes,wall_ms\n";
}

void FrameLog::add(Pipeline& pipeline, const FrameReport& report, std::uint64_t device_bytes) {
  out_ << report.frame << ',' << int(report.tracked) << ',' << pipeline.slam().map().counts().surfels << ','
       << pipeline.semantic().counts().labels << ',' << device_bytes << ',' << resident_host_bytes() << ','
       << report.wall_ms << '\n';
  // Flushed every row: a long run stopped by a signal or a crash keeps its log up to the last frame.
  out_.flush();
  if (!out_) throw std::runtime_error("frame log '" + file_.string() + "': write failed");
}

}  // namespace semap::pipeline
