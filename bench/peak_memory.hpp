#pragma once
// Peak resident set size of this process, for the benchmarks' "peak memory" counters.
#include <sys/resource.h>

namespace granfd::bench {

/// Peak RSS in MiB since the process started.
inline double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace granfd::bench
