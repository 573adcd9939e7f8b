// CPU time of the whole process (every thread: lavapipe's workers included). On this shared
// 2-core machine wall-clock times swing with the other load; the CPU a device stage consumes
// is the steadier figure, so benchmarks report it beside the wall-clock and GPU times.
#pragma once

#include <sys/resource.h>

namespace semap::bench {

inline double process_cpu_ms() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

}  // namespace semap::bench
