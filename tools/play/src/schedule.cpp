#include "flydar/play/schedule.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace flydar::play {

PlayWindow play_window(std::uint64_t file_start_ns, std::uint64_t file_end_ns, double start_s, double end_s) {
  if (!(start_s >= 0.0) || !std::isfinite(start_s)) throw std::invalid_argument("--start must be >= 0 s");
  if (end_s >= 0.0 && end_s < start_s) {
    throw std::invalid_argument("--end (" + std::to_string(end_s) + " s) lies before --start (" +
                                std::to_string(start_s) + " s)");
  }
  PlayWindow w;
  w.start_log_ns = file_start_ns + static_cast<std::uint64_t>(std::llround(start_s * 1e9));
  w.end_log_ns = end_s < 0.0 ? file_end_ns : file_start_ns + static_cast<std::uint64_t>(std::llround(end_s * 1e9));
  return w;
}

Schedule::Schedule(std::uint64_t first_log_ns, std::int64_t wall_start_ns, double rate)
    : first_(first_log_ns), wall_start_(wall_start_ns), rate_(rate) {
  if (!(rate > 0.0) || !std::isfinite(rate)) throw std::invalid_argument("--rate must be a positive factor");
}

std::int64_t Schedule::due_ns(std::uint64_t log_ns) const {
  const double dt = log_ns >= first_ ? static_cast<double>(log_ns - first_) : -static_cast<double>(first_ - log_ns);
  return wall_start_ + static_cast<std::int64_t>(std::llround(dt / rate_));
}

}  // namespace flydar::play
