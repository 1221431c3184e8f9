#include "proc_stats.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "flydar/common/time.hpp"

namespace flydar::load {

std::optional<ProcSample> read_proc(pid_t pid) {
  ProcSample s;
  s.wall_ns = monotonic_now_ns();
  const std::string base = "/proc/" + std::to_string(pid);
  std::ifstream stat(base + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  // Fields after the command name (which may hold spaces) start after the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  const double tick = static_cast<double>(::sysconf(_SC_CLK_TCK));
  s.cpu_s = static_cast<double>(utime + stime) / tick;
  std::ifstream status(base + "/status");
  while (std::getline(status, line)) {
    auto kb = [&](const char* key) {
      return static_cast<double>(std::stoull(line.substr(std::string(key).size()))) / 1024.0;
    };
    if (line.rfind("VmRSS:", 0) == 0) s.rss_mb = kb("VmRSS:");
    if (line.rfind("VmHWM:", 0) == 0) s.peak_rss_mb = kb("VmHWM:");
  }
  return s;
}

double cpu_percent(const ProcSample& a, const ProcSample& b) {
  const double wall = static_cast<double>(b.wall_ns - a.wall_ns) * 1e-9;
  return wall > 0 ? 100.0 * (b.cpu_s - a.cpu_s) / wall : 0.0;
}

}  // namespace flydar::load
