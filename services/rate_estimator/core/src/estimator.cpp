#include "flydar/rate_estimator/estimator.hpp"

#include <cmath>

namespace flydar::rate {

bool Estimator::add(const ImuInput& in) {
  constexpr std::int64_t kResetJumpNs = 1'000'000'000;
  if (!std::isfinite(in.gyro_z_rad_s)) {
    count_rejection("non_finite");
    return false;
  }
  if (have_last_ && in.t_ns <= last_t_ns_) {
    if (last_t_ns_ - in.t_ns > kResetJumpNs) {
      count_event("time_reset");
      reset();
      have_mag_ = false;
    } else {
      count_rejection(in.t_ns == last_t_ns_ ? "duplicate" : "out_of_order");
      return false;
    }
  }
  ImuInput s = in;
  if (s.mag_fresh) {
    if (!std::isfinite(s.mag_x) || !std::isfinite(s.mag_y) || !std::isfinite(s.mag_z)) {
      count_rejection("mag_non_finite");
      s.mag_fresh = false;
    } else if (have_mag_ && s.mag_x == last_mag_[0] && s.mag_y == last_mag_[1] && s.mag_z == last_mag_[2]) {
      // Flagged new but bit-identical: a stuck sensor (real readings always carry noise).
      count_rejection("mag_repeated");
      s.mag_fresh = false;
    } else {
      last_mag_[0] = s.mag_x;
      last_mag_[1] = s.mag_y;
      last_mag_[2] = s.mag_z;
      have_mag_ = true;
    }
  }
  have_last_ = true;
  last_t_ns_ = s.t_ns;
  ++accepted_;
  add_screened(s);
  return true;
}

}  // namespace flydar::rate
