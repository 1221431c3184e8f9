#pragma once
// Magnetometer and PX4's delivery of it.
//
// Field: the Earth's field at the stated location, m_n = F (cos I cos D, cos I sin D, sin I) in
// geographic NED, seen in the body as m_b = R_nb^T m_n; measured as
//   m = S m_b + b_hard + k_motor * throttle + noise, quantised to the sensor's LSB,
// with soft-iron matrix S, hard-iron offset b_hard and a motor-current field k_motor that grows
// with throttle. A spinning body therefore sees x/y sinusoids at the spin rate whose phase is the
// heading from magnetic north (paper eq. 6), shifted and squashed by the distortions.
//
// Timing: the driver samples at its own rate (phase random, jitter uniform +-jitter), a sample is
// available latency_us later; optionally PX4 caps publication at SENS_MAG_RATE. The IMU stream
// carries only the newest published sample and sets its fresh bits when it is new since the
// previous message (older unsent samples are lost; counted).
#include <Eigen/Core>

#include <cstdint>
#include <deque>

#include "flydar/sim/config.hpp"
#include "flight.hpp"
#include "rng.hpp"

namespace flydar::sim {

class MagModel {
 public:
  MagModel(const SimConfig& config, std::uint64_t seed);
  // Next measurement instant, s since the start.
  double next_sample_s() const { return next_s_; }
  // Measures at next_sample_s() (the caller passes the flight state at that instant).
  void sample(const FlightState& s);
  // The noise-free, distortion-free body field (gauss) for a body attitude.
  Eigen::Vector3d earth_field_body(const Eigen::Matrix3d& R_nb) const { return R_nb.transpose() * field_n_; }

  struct Delivery {
    Eigen::Vector3d value = Eigen::Vector3d::Zero();  // the newest published value (stale if not fresh)
    bool fresh = false;
    double measured_s = -1.0;     // measurement instant of `value` (-1 before the first)
    std::uint32_t lost = 0;       // samples measured but never delivered since the previous call
  };
  // What an IMU message at t carries.
  Delivery deliver(double t_s);
  std::uint64_t samples() const { return samples_; }

 private:
  struct Pending {
    double available_s;
    double measured_s;
    Eigen::Vector3d value;
  };
  MagConfig cfg_;
  Rng noise_rng_;
  Rng timing_rng_;
  Eigen::Vector3d field_n_;
  Eigen::Matrix3d soft_;
  double period_s_;
  double phase_s_;
  std::uint64_t k_ = 0;
  double next_s_ = 0.0;
  std::deque<Pending> pending_;
  Delivery last_;
  double last_publish_s_ = -1e18;
  std::uint32_t lost_ = 0;
  std::uint64_t samples_ = 0;
};

}  // namespace flydar::sim
