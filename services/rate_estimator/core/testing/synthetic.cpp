#include "synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::rate::testing {
namespace {

constexpr double kFineDt = 1e-4;

bool inside(const std::vector<std::pair<double, double>>& spans, double t) {
  return std::any_of(spans.begin(), spans.end(), [t](const auto& s) { return t >= s.first && t < s.second; });
}

double command_at(const SyntheticConfig& c, double t) {
  double cmd = c.command.front().rate_hz;
  for (const auto& s : c.command) {
    if (t >= s.t_s) cmd = s.rate_hz;
  }
  if (c.command_noise_hz > 0 && cmd > 0) {
    // Five incommensurate sinusoids with periods 0.5..4 x the time scale; rms command_noise_hz.
    const double periods[] = {0.5, 0.83, 1.37, 2.3, 4.0};
    double v = 0;
    for (int k = 0; k < 5; ++k) v += std::sin(kTwoPi * t / (periods[k] * c.command_noise_time_s) + 1.7 * k);
    cmd += c.command_noise_hz * v * std::sqrt(2.0 / 5.0);
  }
  return cmd;
}

}  // namespace

double Truth::rate_at(double t) const {
  const double i = std::clamp(t / kFineDt, 0.0, static_cast<double>(t_s.size() - 1));
  const auto k = static_cast<std::size_t>(i);
  const std::size_t k1 = std::min(k + 1, t_s.size() - 1);
  const double f = i - static_cast<double>(k);
  return rate_rad_s[k] * (1 - f) + rate_rad_s[k1] * f;
}

double Truth::heading_at(double t) const {
  const double i = std::clamp(t / kFineDt, 0.0, static_cast<double>(t_s.size() - 1));
  const auto k = static_cast<std::size_t>(i);
  const double f = i - static_cast<double>(k);
  return wrap_2pi(heading_rad[k] + rate_rad_s[k] * f * kFineDt);
}

SyntheticRun generate(const SyntheticConfig& c) {
  SyntheticRun run;
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);

  // Truth on a fine grid (unwrapped heading kept internally).
  const auto n = static_cast<std::size_t>(c.duration_s / kFineDt) + 2;
  std::vector<double> psi(n);
  run.truth.t_s.resize(n);
  run.truth.rate_rad_s.resize(n);
  run.truth.heading_rad.resize(n);
  double w = hz_to_rad_s(c.initial_rate_hz >= 0 ? c.initial_rate_hz : c.command.front().rate_hz);
  double p = c.initial_heading_rad;
  const double a = kFineDt / c.tau_s;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kFineDt;
    run.truth.t_s[i] = t;
    run.truth.rate_rad_s[i] = w;
    run.truth.heading_rad[i] = wrap_2pi(p);
    psi[i] = p;
    p += w * kFineDt;
    w += (hz_to_rad_s(command_at(c, t)) - w) * a;
  }
  auto psi_at = [&](double t) {
    const auto k = std::min(static_cast<std::size_t>(std::max(t, 0.0) / kFineDt), n - 1);
    const double f = std::max(t, 0.0) / kFineDt - static_cast<double>(k);
    return psi[k] + run.truth.rate_rad_s[k] * f * kFineDt;
  };

  // Magnetometer readings on their own clock.
  auto mag_reading = [&](double t, double out[3]) {
    const double s = psi_at(t);
    const double bx = c.field_h_g * std::cos(s), by = -c.field_h_g * std::sin(s);
    // The motor current's field, body-fixed, with the throttle ~ (rate / full-throttle rate)^2.
    const double rel = c.motor_full_hz > 0 ? rad_s_to_hz(run.truth.rate_at(t)) / c.motor_full_hz : 0.0;
    const double thr = rel * rel;
    out[0] = c.soft_xx * bx + c.soft_xy * by + c.hard_x_g + c.motor_x_g * thr + c.mag_noise_g * gauss(rng);
    out[1] = c.soft_xy * bx + c.soft_yy * by + c.hard_y_g + c.motor_y_g * thr + c.mag_noise_g * gauss(rng);
    out[2] = c.field_v_g + c.mag_noise_g * gauss(rng);
  };
  const double mag_period = 1.0 / (c.mag_hz * (1.0 + c.mag_clock_ppm * 1e-6));
  std::int64_t grid_k = 0;
  auto grid_instant = [&](std::int64_t k) {
    return c.mag_phase_s + static_cast<double>(k) * mag_period + c.mag_jitter_s * uni(rng);
  };
  double next_mag_t = grid_instant(0);
  double mag[3] = {0, 0, 0};
  bool have_mag = false;
  std::int64_t mag_index = -1, reported_index = -1;

  const double imu_period = 1.0 / c.imu_hz;
  double prev_t = 0.0;
  for (std::int64_t k = 1;; ++k) {
    double t = static_cast<double>(k) * imu_period;
    if (c.imu_jitter_s > 0) t += c.imu_jitter_s * uni(rng);
    if (t >= c.duration_s) break;
    while (next_mag_t + c.mag_latency_s <= t) {
      if (!inside(c.mag_gaps, next_mag_t)) {
        mag_reading(next_mag_t, mag);
        have_mag = true;
        ++mag_index;
      }
      next_mag_t = grid_instant(++grid_k);
    }
    if (inside(c.imu_gaps, t)) {
      prev_t = t;
      continue;
    }
    ImuInput s;
    s.t_ns = s_to_ns(t);
    const double w_true = run.truth.rate_at(t);
    // As PX4 (and the simulator) report it: the mean rate over the IMU interval.
    const double w_mean = (psi_at(t) - psi_at(prev_t)) / (t - prev_t);
    prev_t = t;
    double g = w_mean - c.gyro_bias_rad_s + c.gyro_noise_rad_s * gauss(rng);
    if (std::abs(g) > c.gyro_range_rad_s) {
      if (c.gyro_wraps) {
        g -= std::copysign(2.0 * c.gyro_range_rad_s, g);
      } else {
        g = std::copysign(c.gyro_range_rad_s, g);
      }
    }
    s.gyro_z_rad_s = g;
    s.gyro_clipped = !c.gyro_wraps && std::abs(g) >= c.gyro_range_rad_s * 0.99;
    s.gyro_range_rad_s = c.gyro_range_rad_s;
    // Accelerometer: centripetal (-w^2 r), tangential (dw/dt x r), gravity leaking through the
    // spin-axis tilt (fixed in the world, so it turns at the spin rate in the body), bias, noise.
    {
      const double wd = (run.truth.rate_at(t + 1e-3) - run.truth.rate_at(t - 1e-3)) / 2e-3;
      const double psi_t = psi_at(t);
      const double gt = 9.80665 * c.tilt_rad;
      double ax = -w_true * w_true * c.imu_offset_x_m - wd * c.imu_offset_y_m + gt * std::cos(psi_t) +
                  c.accel_bias_x_m_s2 + c.accel_noise_m_s2 * gauss(rng);
      double ay = -w_true * w_true * c.imu_offset_y_m + wd * c.imu_offset_x_m - gt * std::sin(psi_t) +
                  c.accel_bias_y_m_s2 + c.accel_noise_m_s2 * gauss(rng);
      s.accel_x = std::clamp(ax, -c.accel_range_m_s2, c.accel_range_m_s2);
      s.accel_y = std::clamp(ay, -c.accel_range_m_s2, c.accel_range_m_s2);
      s.accel_z = -9.80665 + c.accel_noise_m_s2 * gauss(rng);
      s.accel_fresh = true;
    }
    s.mag_x = mag[0];
    s.mag_y = mag[1];
    s.mag_z = mag[2];
    s.mag_fresh = have_mag && mag_index != reported_index;
    reported_index = mag_index;
    run.samples.push_back(s);
  }
  return run;
}

}  // namespace flydar::rate::testing
