#pragma once
// CPU time and memory of a process from /proc/<pid>/stat and /proc/<pid>/status (Linux).
#include <sys/types.h>

#include <cstdint>
#include <optional>

namespace flydar::load {

struct ProcSample {
  std::int64_t wall_ns = 0;  // monotonic_now_ns() when read
  double cpu_s = 0.0;        // utime + stime
  double rss_mb = 0.0;       // VmRSS, MiB
  double peak_rss_mb = 0.0;  // VmHWM, MiB
};

// nullopt if the process is gone.
std::optional<ProcSample> read_proc(pid_t pid);

// CPU use between two samples, percent of one core.
double cpu_percent(const ProcSample& a, const ProcSample& b);

}  // namespace flydar::load
