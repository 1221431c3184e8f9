#pragma once
// Ideal rate-estimator ticks from simulator truth: the true rate and compass heading interpolated
// (the heading along its shorter step, i.e. unwrapped) onto a fixed tick grid. For measuring what
// the laser path adds on its own, without an estimator's errors.
#include <cstdint>
#include <optional>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::eval_scan {

class IdealTicks {
 public:
  explicit IdealTicks(double tick_hz) : tick_ns_(s_to_ns(1.0 / tick_hz)) {}

  // One truth sample (rate rad/s, compass heading rad); calls emit(t_ns, rate_rad_s, heading_rad)
  // for every tick between the previous sample and this one.
  template <typename Emit>
  void add(std::int64_t t_ns, double rate_rad_s, double heading_rad, Emit&& emit) {
    if (last_) {
      if (next_ns_ == 0) next_ns_ = (last_->t_ns / tick_ns_ + 1) * tick_ns_;
      while (next_ns_ <= t_ns) {
        const double f = static_cast<double>(next_ns_ - last_->t_ns) / static_cast<double>(t_ns - last_->t_ns);
        emit(next_ns_, last_->rate + f * (rate_rad_s - last_->rate),
             wrap_2pi(last_->heading + f * wrap_pi(heading_rad - last_->heading)));
        next_ns_ += tick_ns_;
      }
    }
    last_ = Sample{t_ns, rate_rad_s, heading_rad};
  }

 private:
  struct Sample {
    std::int64_t t_ns;
    double rate, heading;
  };
  std::int64_t tick_ns_;
  std::int64_t next_ns_ = 0;
  std::optional<Sample> last_;
};

}  // namespace flydar::eval_scan
