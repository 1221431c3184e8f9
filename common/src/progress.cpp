#include "flydar/common/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "flydar/common/time.hpp"

namespace flydar {

Progress::Progress(std::string label, std::uint64_t total, bool quiet)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1),
      start_ns_(monotonic_now_ns()) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::update(std::uint64_t done, const std::string& note) {
  done_ = done;
  const std::int64_t now = monotonic_now_ns();
  const std::int64_t period = tty_ ? 100 * kNsPerMs : 5 * kNsPerSec;
  if (now - last_draw_ns_ >= period) {
    last_draw_ns_ = now;
    draw(false, note);
  }
}

void Progress::finish(const std::string& note) {
  if (finished_) return;
  finished_ = true;
  if (total_ > 0) done_ = std::max(done_, total_);
  draw(true, note);
}

void Progress::draw(bool final_line, const std::string& note) {
  if (quiet_) return;
  const double elapsed = ns_to_s(monotonic_now_ns() - start_ns_);
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  char line[256];
  if (total_ > 0) {
    const double frac = std::min(1.0, static_cast<double>(done_) / static_cast<double>(total_));
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(width - filled), '.');
    const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done_, total_)) / rate : 0.0;
    std::snprintf(line, sizeof line, "%s [%s] %5.1f%%  %llu/%llu  %.0f/s  %s %.0fs %s", label_.c_str(), bar.c_str(),
                  frac * 100.0, static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_), rate,
                  final_line ? "took" : "eta", final_line ? elapsed : eta, note.c_str());
  } else {
    std::snprintf(line, sizeof line, "%s %llu  %.0f/s  %.0fs %s", label_.c_str(),
                  static_cast<unsigned long long>(done_), rate, elapsed, note.c_str());
  }
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", line, final_line ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

}  // namespace flydar
