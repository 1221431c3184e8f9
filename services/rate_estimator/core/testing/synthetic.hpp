#pragma once
// A small synthetic spinning-IMU generator for the estimator's unit tests (and for benchmarks
// until/unless the full simulator is used): a rate profile through first-order dynamics, a
// clean Earth field with hard/soft iron and white noise sampled on the magnetometer's own clock,
// delivered PX4-style (latest value + fresh flag) in IMU messages, and a gyro that clips or
// wraps (inverts polarity) beyond its range. Not a model of anything in particular: the
// simulator (tools/sim) is the faithful one.
#include <cstdint>
#include <functional>
#include <vector>

#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate::testing {

struct RateStep {
  double t_s;        // from this time on...
  double rate_hz;    // ...the command is this
};

struct SyntheticConfig {
  double duration_s = 20.0;
  std::vector<RateStep> command{{0.0, 8.0}};
  double initial_rate_hz = -1;    // < 0: start at the first command
  double tau_s = 0.3;             // first-order rate response to the command
  double command_noise_hz = 0.0;  // pilot-like wander added to the command: rms of a sum of sinusoids
  double command_noise_time_s = 2.0;  // its time scale
  double initial_heading_rad = 0.3;
  double imu_hz = 250.0;
  double imu_jitter_s = 0.0;      // uniform +- jitter of IMU sample instants
  double mag_hz = 100.0;
  double mag_clock_ppm = 150.0;   // magnetometer clock error vs the IMU clock
  double mag_phase_s = 0.0013;    // first magnetometer instant
  double field_h_g = 0.30;        // horizontal Earth field, gauss
  double field_v_g = 0.35;        // vertical (down) component, gauss
  double mag_noise_g = 0.003;     // per axis, 1 sigma
  double hard_x_g = 0.0, hard_y_g = 0.0;   // hard-iron offset, body frame
  double soft_xx = 1.0, soft_xy = 0.0, soft_yy = 1.0;  // symmetric soft-iron matrix
  double motor_x_g = 0.0, motor_y_g = 0.0;  // motor current's field at full throttle, body frame
  double motor_full_hz = 8.2;     // spin rate at full throttle (throttle ~ (rate / this)^2)
  double gyro_range_rad_s = 34.906585;
  bool gyro_wraps = false;        // beyond range: wraps to the other sign instead of clipping
  double gyro_noise_rad_s = 0.003;  // per sample, 1 sigma (on the mean rate over each IMU interval)
  double gyro_bias_rad_s = 0.01;
  double mag_latency_s = 0.0;     // measurement -> delivered
  double mag_jitter_s = 0.0;      // uniform +- jitter of magnetometer instants around their grid
  double imu_offset_x_m = 0.03, imu_offset_y_m = 0.01;  // IMU position from the spin axis
  double accel_noise_m_s2 = 0.04;
  double accel_bias_x_m_s2 = 0.05, accel_bias_y_m_s2 = -0.03;
  double tilt_rad = 0.0035;       // spin-axis tilt: gravity leaks into the body x/y accelerometer
  double accel_range_m_s2 = 156.9;
  std::vector<std::pair<double, double>> imu_gaps;   // [t0, t1): no IMU samples at all
  std::vector<std::pair<double, double>> mag_gaps;   // [t0, t1): magnetometer delivers nothing new
  std::uint32_t seed = 1;
};

struct Truth {
  std::vector<double> t_s, rate_rad_s, heading_rad;  // on a fine grid (10 kHz)
  double rate_at(double t) const;
  double heading_at(double t) const;   // [0, 2 pi)
};

struct SyntheticRun {
  std::vector<ImuInput> samples;
  Truth truth;
};

SyntheticRun generate(const SyntheticConfig& config);

}  // namespace flydar::rate::testing
