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
  bool mag_rejected = false;
  if (in.mag_fresh) {
    if (!std::isfinite(in.mag_x) || !std::isfinite(in.mag_y) || !std::isfinite(in.mag_z)) {
      count_rejection("mag_non_finite");
      mag_rejected = true;
    } else if (have_mag_ && in.mag_x == last_mag_[0] && in.mag_y == last_mag_[1] && in.mag_z == last_mag_[2]) {
      // Flagged new but bit-identical: a stuck sensor (real readings always carry noise).
      count_rejection("mag_repeated");
      mag_rejected = true;
    } else {
      last_mag_[0] = in.mag_x;
      last_mag_[1] = in.mag_y;
      last_mag_[2] = in.mag_z;
      have_mag_ = true;
    }
  }
  have_last_ = true;
  last_t_ns_ = in.t_ns;
  ++accepted_;
  if (mag_rejected) {
    ImuInput s = in;  // the gyro and accelerometer still count
    s.mag_fresh = false;
    add_screened(s);
  } else {
    add_screened(in);  // (no copy on the usual path)
  }
  return true;
}

}  // namespace flydar::rate
