#include "flydar/rate_estimator/quadrature_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::rate {

QuadratureTracker::QuadratureTracker(const QuadratureTrackerConfig& config)
    : config_(config), iron_(config.iron), timing_(config.timing) {
  reset();
}

void QuadratureTracker::reset() {
  iron_.reset();
  timing_.reset();
  north_.reset();
  have_t0_ = false;
  t_ = 0;
  last_mag_t_ = last_imu_t_ = -1e9;
  saturated_ = false;
  running_ = false;
  state_ = State::Initialising;
  for (auto& v : x_) v = 0;
  for (auto& row : p_)
    for (auto& v : row) v = 0;
  radial_var_ = 0.05 * 0.05;
  have_bias_ = false;
  acq_.clear();
}

double QuadratureTracker::phase_noise_rad() const {
  return std::sqrt(std::max(radial_var_, config_.phase_noise_floor_rad * config_.phase_noise_floor_rad));
}

void QuadratureTracker::predict(double dt) {
  if (dt <= 0) return;
  const double h = 0.5 * dt * dt;
  // x = F x
  x_[0] += dt * x_[1] + h * x_[2];
  x_[1] += dt * x_[2];
  // P = F P F' + Q, F = [[1 dt h 0] [0 1 dt 0] [0 0 1 0] [0 0 0 1]]
  double a[4][4];
  for (int j = 0; j < 4; ++j) {
    a[0][j] = p_[0][j] + dt * p_[1][j] + h * p_[2][j];
    a[1][j] = p_[1][j] + dt * p_[2][j];
    a[2][j] = p_[2][j];
    a[3][j] = p_[3][j];
  }
  for (int i = 0; i < 4; ++i) {
    p_[i][0] = a[i][0] + dt * a[i][1] + h * a[i][2];
    p_[i][1] = a[i][1] + dt * a[i][2];
    p_[i][2] = a[i][2];
    p_[i][3] = a[i][3];
  }
  const double q = t_ < manoeuvre_until_ ? config_.jerk_psd_manoeuvre : config_.jerk_psd;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  p_[0][0] += q * dt3 * dt2 / 20.0;
  p_[0][1] += q * dt2 * dt2 / 8.0;
  p_[0][2] += q * dt3 / 6.0;
  p_[1][1] += q * dt3 / 3.0;
  p_[1][2] += q * dt2 / 2.0;
  p_[2][2] += q * dt;
  p_[1][0] = p_[0][1];
  p_[2][0] = p_[0][2];
  p_[2][1] = p_[1][2];
  p_[3][3] += config_.gyro_bias_walk * config_.gyro_bias_walk * dt;
}

double QuadratureTracker::update(double innovation, const double h[4], double r) {
  double ph[4];
  for (int i = 0; i < 4; ++i) ph[i] = p_[i][0] * h[0] + p_[i][1] * h[1] + p_[i][2] * h[2] + p_[i][3] * h[3];
  const double s = h[0] * ph[0] + h[1] * ph[1] + h[2] * ph[2] + h[3] * ph[3] + r;
  const double nis = innovation * innovation / s;
  if (nis > config_.gate_sigma * config_.gate_sigma) return nis;  // caller treats it as an outlier
  for (int i = 0; i < 4; ++i) x_[i] += ph[i] / s * innovation;
  for (int i = 0; i < 4; ++i)
    for (int j = i; j < 4; ++j) p_[i][j] = p_[j][i] = p_[i][j] - ph[i] * ph[j] / s;
  return nis;
}

void QuadratureTracker::note_innovation(double nis, double t) {
  nis_mean_ += 0.1 * (nis - nis_mean_);
  if (nis_mean_ > config_.manoeuvre_nis) manoeuvre_until_ = t + config_.manoeuvre_hold_s;
}

void QuadratureTracker::lose(const char* why) {
  count_event(why);
  running_ = false;
  state_ = State::Lost;
  acq_.clear();
}

bool QuadratureTracker::gyro_usable(const ImuInput& s) {
  const double range = s.gyro_range_rad_s > 0 ? s.gyro_range_rad_s : config_.gyro_range_rad_s;
  const double limit = range * (1.0 - config_.gyro_margin);
  if (s.gyro_clipped || std::abs(s.gyro_z_rad_s) >= limit) return false;
  if (running_ && state_ == State::Tracking) {
    // The tracked rate is beyond the range: a reading inside it cannot be true.
    const double w = x_[1];
    if (std::abs(w) > limit + 3.0 * std::sqrt(p_[1][1]) + 0.5) {
      count_event(s.gyro_z_rad_s * w < 0 ? "gyro_inverted" : "gyro_implausible");
      return false;
    }
  }
  return true;
}

void QuadratureTracker::add_screened(const ImuInput& s) {
  if (!have_t0_) {
    have_t0_ = true;
    t0_ns_ = s.t_ns;
  }
  const double t = ns_to_s(s.t_ns - t0_ns_);
  const MagTiming::Estimate when = timing_.update(t, s.mag_fresh);
  if (running_ && t - last_imu_t_ > config_.gap_s) lose("imu_gap");
  last_imu_t_ = t;
  if (running_) predict(t - t_);
  t_ = t;

  gyro_ = s.gyro_z_rad_s;
  const bool usable = gyro_usable(s);
  saturated_ = !usable;
  if (running_ && usable && s.gyro_fresh) {
    const double h[4] = {0, 1, 0, -1};
    if (!have_bias_) {
      x_[3] = x_[1] - gyro_;
      p_[3][3] = p_[1][1] + config_.gyro_noise_rad_s * config_.gyro_noise_rad_s;
      for (int i = 0; i < 3; ++i) p_[i][3] = p_[3][i] = 0;
      have_bias_ = true;
    }
    const double nis = update(gyro_ - (x_[1] - x_[3]), h, config_.gyro_noise_rad_s * config_.gyro_noise_rad_s);
    if (nis > config_.gate_sigma * config_.gate_sigma) {
      count_event("gyro_gated");
    } else {
      note_innovation(nis, t);
    }
  }

  if (!s.mag_fresh) return;
  if (running_ && t - last_mag_t_ > config_.gap_s) lose("mag_gap");
  last_mag_t_ = t;
  if (!running_ || std::abs(x_[1]) > hz_to_rad_s(config_.min_spin_hz)) iron_.add(s.mag_x, s.mag_y);
  if (!iron_.valid()) return;
  double ux = 0, uy = 0;
  iron_.apply(s.mag_x, s.mag_y, ux, uy);
  const double radial = std::hypot(ux, uy) - 1.0;
  const double phase = std::atan2(-uy, ux);
  if (!running_) {
    acquire(t, phase, when.age_s);
    return;
  }
  const double tau = when.age_s;
  const double h[4] = {1, -tau, 0.5 * tau * tau, 0};
  const double predicted = x_[0] - tau * x_[1] + 0.5 * tau * tau * x_[2];
  const double innovation = wrap_pi(phase - predicted);
  const double noise = phase_noise_rad();
  const double r = noise * noise + x_[1] * x_[1] * when.var_s2;
  const double nis = update(innovation, h, r);
  if (nis > config_.gate_sigma * config_.gate_sigma) {
    count_event("mag_gated");
    if (++outliers_ > config_.max_outliers) lose("lock_lost");
    return;
  }
  outliers_ = 0;
  radial_var_ += 0.01 * (radial * radial - radial_var_);
  note_innovation(nis, t);
  if (state_ != State::Tracking && ++good_updates_ >= config_.lock_updates) {
    state_ = State::Tracking;
    north_.reset();
    count_event("locked");
  }
}

void QuadratureTracker::acquire(double t, double phase, double age) {
  acq_.push_back({t - age, phase});
  while (acq_.size() > 6) acq_.pop_front();
  if (acq_.size() < 5) return;

  // Rate from consecutive phase increments.
  std::vector<double> rates;
  double dt_sum = 0;
  for (std::size_t i = 1; i < acq_.size(); ++i) {
    const double dt = acq_[i].t - acq_[i - 1].t;
    if (dt <= 0) return;
    rates.push_back(wrap_pi(acq_[i].phase - acq_[i - 1].phase) / dt);
    dt_sum += dt;
  }
  std::sort(rates.begin(), rates.end());
  const double spread = rates.back() - rates.front();
  double w = rates[rates.size() / 2];
  if (spread > 0.5 * kTwoPi) return;  // not yet consistent (the calibration may still be settling)
  const double alias = kTwoPi / (dt_sum / static_cast<double>(rates.size()));  // rate of one extra turn per sample

  // The gyro resolves aliasing: a usable reading picks the nearest alias, a clipped one a lower bound.
  const double range = config_.gyro_range_rad_s * (1.0 - config_.gyro_margin);
  if (!saturated_) {
    const double wg = gyro_ + (have_bias_ ? x_[3] : 0.0);
    const double n = std::round((wg - w) / alias);
    if (std::abs(w + n * alias - wg) < 3.0) {
      w += n * alias;
    } else {
      count_event("gyro_inconsistent");
    }
  } else if (gyro_ != 0.0) {
    const double sign = gyro_ > 0 ? 1.0 : -1.0;
    while (sign * w < 0.95 * range) w += sign * alias;
  }

  const double noise = phase_noise_rad();
  running_ = true;
  state_ = State::Initialising;
  x_[0] = acq_.back().phase + w * (t - acq_.back().t);
  x_[1] = w;
  x_[2] = 0;
  for (auto& row : p_)
    for (auto& v : row) v = 0;
  p_[0][0] = noise * noise + w * w * 1e-5;
  p_[1][1] = std::pow(std::max(spread, 2.0 * noise / (dt_sum / static_cast<double>(rates.size()))), 2);
  p_[2][2] = 25.0;
  p_[3][3] = have_bias_ ? std::max(p_[3][3], 1e-4) : 1.0;
  if (!saturated_) {
    x_[3] = w - gyro_;
    have_bias_ = true;
    p_[3][3] = p_[1][1] + config_.gyro_noise_rad_s * config_.gyro_noise_rad_s;
    p_[1][3] = p_[3][1] = p_[1][1];  // b = w - gyro: fully correlated with the rate
  }
  good_updates_ = 0;
  outliers_ = 0;
  nis_mean_ = 1.0;
  manoeuvre_until_ = t + config_.manoeuvre_hold_s;
  acq_.clear();
  count_event("acquired");
}

RateOutput QuadratureTracker::tick(std::int64_t t_ns) {
  RateOutput out;
  out.t_ns = t_ns;
  out.method = Method::Own;
  out.gyro_saturated = saturated_;
  out.gyro_bias_rad_s = x_[3];
  const double t = have_t0_ ? ns_to_s(t_ns - t0_ns_) : 0.0;
  if (running_ && (t - last_mag_t_ > config_.gap_s || t - last_imu_t_ > config_.gap_s)) {
    lose(t - last_imu_t_ > config_.gap_s ? "imu_gap" : "mag_gap");
  }
  if (!running_) {
    out.state = state_;
    out.rate_rad_s = saturated_ ? 0.0 : gyro_ + (have_bias_ ? x_[3] : 0.0);
    out.rate_variance = saturated_ ? 1e6 : p_[3][3] + config_.gyro_noise_rad_s * config_.gyro_noise_rad_s;
    out.heading_variance = kPi * kPi;
    out.revolution = north_.count();
    return out;
  }
  const double dt = t - t_;
  const double h = 0.5 * dt * dt;
  const double psi = x_[0] + dt * x_[1] + h * x_[2];
  const double w = x_[1] + dt * x_[2];
  double var_psi = p_[0][0] + 2 * dt * p_[0][1] + 2 * h * p_[0][2] + dt * dt * p_[1][1] + 2 * dt * h * p_[1][2] +
                   h * h * p_[2][2];
  double var_w = p_[1][1] + 2 * dt * p_[1][2] + dt * dt * p_[2][2];
  if (dt > 0) {
    const double q = t_ < manoeuvre_until_ ? config_.jerk_psd_manoeuvre : config_.jerk_psd;
    var_psi += q * std::pow(dt, 5) / 20.0;
    var_w += q * std::pow(dt, 3) / 3.0;
  }
  out.state = state_;
  out.rate_rad_s = w;
  out.rate_variance = var_w;
  out.heading_rad = wrap_2pi(psi);
  out.heading_variance = var_psi;
  out.heading_valid = state_ == State::Tracking;
  out.revolution = out.heading_valid ? north_.update(out.heading_rad) : north_.count();
  return out;
}

}  // namespace flydar::rate
