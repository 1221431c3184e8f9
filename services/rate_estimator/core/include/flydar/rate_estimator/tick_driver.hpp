#pragma once
// Runs an estimator at a fixed tick from a stream of IMU samples.
//
// Ticks lie on the absolute grid k / tick_hz of the host clock. Each sample is added first; then
// every tick up to the sample's instant is computed. So tick k is produced as soon as the first
// sample at or after it has arrived, and may use that sample (which lies less than one IMU period
// after the tick). During an input gap the live node calls advance_to(now) so the ticks (and the
// "lost" state) keep coming; ticks for a gap longer than max_catch_up_s are skipped and counted,
// never produced in a burst.
#include <cstdint>
#include <functional>

#include "flydar/rate_estimator/estimator.hpp"

namespace flydar::rate {

class TickDriver {
 public:
  using Sink = std::function<void(const RateOutput&)>;

  TickDriver(Estimator& estimator, double tick_hz, double max_catch_up_s = 5.0);

  // Adds one sample and emits the ticks it completes.
  void add(const ImuInput& sample, const Sink& sink);
  // Emits the ticks up to t_ns without new data (live gaps).
  void advance_to(std::int64_t t_ns, const Sink& sink);

  std::int64_t period_ns() const { return period_ns_; }
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t ticks_skipped() const { return skipped_; }
  // Times the grid restarted because accepted samples went back in time (an estimator time reset).
  std::uint64_t regrids() const { return regrids_; }
  std::int64_t next_tick_ns() const { return next_ns_; }

 private:
  Estimator& estimator_;
  std::int64_t period_ns_;
  std::int64_t max_catch_up_ns_;
  bool started_ = false;
  std::int64_t next_ns_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t skipped_ = 0;
  std::uint64_t regrids_ = 0;
};

}  // namespace flydar::rate
