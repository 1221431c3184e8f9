#include "flydar/rate_estimator/paper_ekf.hpp"

#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::rate {

PaperEkf::PaperEkf(const PaperEkfConfig& config)
    : config_(config), ts_(1.0 / config.tick_hz), centre_(config.centre_time_s) {
  reset();
}

void PaperEkf::reset() {
  have_imu_ = have_mag_ = running_ = spinning_ = false;
  centre_.reset();
  x_[0] = config_.initial_bias_rad_s;
  x_[1] = x_[2] = 0;
  rate_ = 0;
  north_.reset();
}

void PaperEkf::add_screened(const ImuInput& s) {
  have_imu_ = true;
  imu_t_ns_ = s.t_ns;
  u_ = s.gyro_z_rad_s;
  if (std::abs(u_) > hz_to_rad_s(config_.start_rate_hz)) spinning_ = true;
  const double range = s.gyro_range_rad_s;
  saturated_ = s.gyro_clipped || (range > 0 && std::abs(u_) >= range);
  if (s.mag_fresh) {
    double mx = s.mag_x, my = s.mag_y;
    if (config_.centre_magnetometer) {
      // The mean over the last revolution at the current rate: the gyro's until the EKF runs.
      centre_.add(s.t_ns, mx, my);
      double cx = 0, cy = 0;
      centre_.mean(running_ ? rate_ : u_, cx, cy);
      mx -= cx;
      my -= cy;
    }
    const double norm = std::sqrt(mx * mx + my * my + s.mag_z * s.mag_z);
    if (norm > 0) {
      const double xn = mx / norm, yn = my / norm;
      have_mag_ = true;
      mag_t_ns_ = s.t_ns;
      mag_xn_ = xn;
      mag_r_ = std::hypot(xn, yn);
      mag_theta_ = std::atan2(-yn, xn);
    }
  }
}

void PaperEkf::restart(double z, double z_previous) {
  running_ = true;
  x_[1] = z;
  x_[2] = z_previous;
  for (auto& row : p_) row[0] = row[1] = row[2] = 0;
  p_[0][0] = config_.initial_bias_var;
  p_[1][1] = p_[2][2] = config_.r;
}

RateOutput PaperEkf::tick(std::int64_t t_ns) {
  RateOutput out;
  out.t_ns = t_ns;
  out.method = Method::Paper;
  out.gyro_saturated = saturated_;
  const std::int64_t gap = static_cast<std::int64_t>(config_.gap_s * 1e9);
  if (!have_imu_ || !have_mag_ || !spinning_) {
    out.state = State::Initialising;
    out.rate_rad_s = u_;
    return out;
  }
  if (t_ns - imu_t_ns_ > gap || t_ns - mag_t_ns_ > gap) {
    running_ = false;  // restart the sinusoid states (the bias is kept) when data returns
    out.state = State::Lost;
    out.rate_rad_s = rate_;
    out.gyro_bias_rad_s = x_[0];
    out.rate_variance = p_[0][0];
    return out;
  }

  // Eq. 19: the newest magnetometer sample extrapolated to this tick with the previous rate.
  const double dt = ns_to_s(t_ns - mag_t_ns_);
  if (!running_) rate_ = u_ + x_[0];  // (re)start: no previous estimate, the gyro and the bias
  const double phase = mag_theta_ + rate_ * dt;
  const double c = std::cos(mag_theta_);
  const bool use_ratio = std::abs(c) >= config_.cos_floor;
  const double z = use_ratio ? mag_xn_ * std::cos(phase) / c : mag_r_ * std::cos(phase);
  z_ = z;
  if (!running_) {
    // y_{k-1} is the same sinusoid one tick earlier (eq. 19 at t_k - Ts), consistent with eq. 16's
    // predictor, not a copy of y_k. (On the simulated rig this alone changed nothing measurable:
    // the ring after the spin-up came from the centring, see the header.)
    const double previous = mag_theta_ + rate_ * (dt - ts_);
    const double z_previous = use_ratio ? mag_xn_ * std::cos(previous) / c : mag_r_ * std::cos(previous);
    restart(z, z_previous);
    start_ns_ = t_ns;
  } else {
    // Prediction, eq. 16, and its Jacobian.
    const double w = (u_ + x_[0]) * ts_;
    const double cw = std::cos(w), sw = std::sin(w);
    const double f10 = -2.0 * sw * ts_ * x_[1];
    const double f11 = 2.0 * cw;
    const double x1 = f11 * x_[1] - x_[2];
    x_[2] = x_[1];
    x_[1] = x1;
    // P = F P F' + Q with F = [[1,0,0],[f10,f11,-1],[0,1,0]].
    double fp[3][3];
    for (int j = 0; j < 3; ++j) {
      fp[0][j] = p_[0][j];
      fp[1][j] = f10 * p_[0][j] + f11 * p_[1][j] - p_[2][j];
      fp[2][j] = p_[1][j];
    }
    double np[3][3];
    for (int i = 0; i < 3; ++i) {
      np[i][0] = fp[i][0];
      np[i][1] = fp[i][0] * f10 + fp[i][1] * f11 - fp[i][2];
      np[i][2] = fp[i][1];
    }
    np[0][0] += config_.q_bias;
    np[1][1] += config_.q_y;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) p_[i][j] = np[i][j];

    // Update with z (eq. 17: H = [0 1 0]).
    const double s = p_[1][1] + config_.r;
    const double innov = z - x_[1];
    double k[3];
    for (int i = 0; i < 3; ++i) k[i] = p_[i][1] / s;
    for (int i = 0; i < 3; ++i) x_[i] += k[i] * innov;
    double p1[3];
    for (int j = 0; j < 3; ++j) p1[j] = p_[1][j];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) p_[i][j] -= k[i] * p1[j];
  }

  rate_ = u_ + x_[0];  // eq. 8 (see the header on the sign of eq. 18)
  out.state = (t_ns - start_ns_) >= static_cast<std::int64_t>(config_.lock_s * 1e9) ? State::Tracking
                                                                                     : State::Initialising;
  out.rate_rad_s = rate_;
  out.gyro_bias_rad_s = x_[0];
  out.rate_variance = p_[0][0];
  out.heading_rad = wrap_2pi(phase);
  out.heading_valid = out.state == State::Tracking;
  out.heading_variance = mag_r_ > 0 ? config_.r / (mag_r_ * mag_r_) + p_[0][0] * dt * dt : kPi * kPi;
  out.revolution = out.heading_valid ? north_.update(out.heading_rad) : north_.count();
  return out;
}

}  // namespace flydar::rate
