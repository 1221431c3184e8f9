#include "flydar/rate_estimator/tick_driver.hpp"

#include <cmath>

namespace flydar::rate {

TickDriver::TickDriver(Estimator& estimator, double tick_hz, double max_catch_up_s)
    : estimator_(estimator),
      period_ns_(static_cast<std::int64_t>(std::llround(1e9 / tick_hz))),
      max_catch_up_ns_(static_cast<std::int64_t>(max_catch_up_s * 1e9)) {}

void TickDriver::add(const ImuInput& sample, const Sink& sink) {
  const bool accepted = estimator_.add(sample);
  if (!accepted) return;
  // Time went back by more than a tick and the estimator accepted it: it restarted on a clock
  // reset (an upstream process restarted with another host-clock offset). Restart the grid too,
  // or no tick would come until the new clock caught up with the old grid.
  if (started_ && sample.t_ns < next_ns_ - period_ns_) {
    started_ = false;
    ++regrids_;
  }
  if (!started_) {
    started_ = true;
    // First tick: the first grid point at or after the first sample.
    next_ns_ = (sample.t_ns / period_ns_) * period_ns_;
    if (next_ns_ < sample.t_ns) next_ns_ += period_ns_;
  }
  advance_to(sample.t_ns, sink);
}

void TickDriver::advance_to(std::int64_t t_ns, const Sink& sink) {
  if (!started_) return;
  if (t_ns - next_ns_ > max_catch_up_ns_) {
    // A long gap: jump the grid forward instead of emitting a burst of stale ticks.
    const std::int64_t n = (t_ns - next_ns_) / period_ns_;
    skipped_ += static_cast<std::uint64_t>(n);
    next_ns_ += n * period_ns_;
  }
  while (next_ns_ <= t_ns) {
    sink(estimator_.tick(next_ns_));
    ++ticks_;
    next_ns_ += period_ns_;
  }
}

}  // namespace flydar::rate
