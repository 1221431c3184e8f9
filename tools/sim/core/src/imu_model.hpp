#pragma once
// Inertial sensor models of the autopilot's IMU (PX4 on a Pixracer-class board).
//
// Gyro: raw samples at gyro.raw_rate_hz, each = true body rate + bias (random walk) + white noise
// (sigma = noise density * sqrt(raw rate), the discrete equivalent of a white rate noise),
// quantised to the 16-bit output and range-limited per axis: clipped at full scale (flagged), or
// wrapped two's-complement beyond it (the polarity inversion some ICM-206xx parts show; flagged
// only when a wrapped value lands at full scale, as a driver would see it). Each IMU sample is the
// mean of the raw samples in its period, as PX4 averages its FIFO.
// Accelerometer: specific force at the IMU's position (gravity, the hub's acceleration, and the
// tangential and centripetal terms of the rotating body), bias, white noise, 16-bit quantisation,
// per-axis clipping at its range.
// Barometer: ISA pressure at the hub height plus white noise.
#include <Eigen/Core>

#include <cstdint>

#include "flydar/sim/config.hpp"
#include "flight.hpp"
#include "rng.hpp"

namespace flydar::sim {

class GyroModel {
 public:
  GyroModel(const GyroConfig& config, std::uint64_t seed);
  // One raw sample at t with the true body rate (rad/s); added to the current averaging window.
  void raw_sample(double t_s, const Eigen::Vector3d& omega_b);
  // Closes the window: mean of its raw samples and the axes that reached full scale.
  void take(Eigen::Vector3d& mean_rad_s, std::uint8_t& clipping);
  // Range handling of one axis in counts (public for tests): returns the output counts.
  static long range_limit(long counts, long limit, GyroOverRange mode, bool& flagged);
  double range_rad_s() const;
  const Eigen::Vector3d& bias_rad_s() const { return bias_; }

 private:
  GyroConfig cfg_;
  Rng rng_;
  Eigen::Vector3d bias_;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
  int count_ = 0;
  std::uint8_t clip_ = 0;
  double last_t_ = 0.0;
  long limit_counts_;
};

class AccelModel {
 public:
  AccelModel(const AccelConfig& config, double imu_rate_hz, std::uint64_t seed);
  // Specific force at `offset_b` (body FRD) for the flight state.
  static Eigen::Vector3d specific_force(const FlightState& s, const Eigen::Vector3d& offset_b);
  Eigen::Vector3d measure(const FlightState& s, const Eigen::Vector3d& offset_b);

 private:
  AccelConfig cfg_;
  Rng rng_;
  Eigen::Vector3d bias_;
  double sigma_;
};

// ISA pressure (hPa) at an altitude above sea level (m), and its inverse.
double isa_pressure_hpa(double altitude_m);
double isa_altitude_m(double pressure_hpa);

}  // namespace flydar::sim
