#pragma once
// Spin and flight of the airframe: the rate follows a command through first-order dynamics,
// the spin axis wobbles (plus the tilt that horizontal acceleration needs), the hub follows the
// scenario's vertical profile and horizontal path or hover drift.
//
// The spin rate is integrated in steps of kStepS: each step applies the exact first-order
// response to the command at the step's midpoint; within a step the rate is linear and the
// spin angle its exact (quadratic) integral, so truth rate and heading are consistent at every
// instant. Translation and tilt are analytic functions of time, evaluated at the step ends and
// interpolated linearly within a step (they change little in 1 ms; this keeps a 16 kHz laser cheap).
//
// Attitude: R_nb = R_tilt * Rz(psi), body FRD -> geographic NED; psi is the spin angle from
// geographic north (clockwise from above), R_tilt = exp([theta]x) for a horizontal tilt
// rotation vector theta (NED).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>

#include "flydar/sim/config.hpp"
#include "flydar/sim/profiles.hpp"
#include "flydar/sim/world.hpp"
#include "rng.hpp"
#include "smooth_noise.hpp"

namespace flydar::sim {

struct FlightState {
  double t_s = 0.0;
  double rate = 0.0;             // spin rate d psi / dt, rad/s
  double rate_dot = 0.0;         // rad/s^2
  double psi = 0.0;              // spin angle from geographic north, rad (unwrapped)
  double rate_command_hz = 0.0;
  double throttle = 0.0;
  bool airborne = false;
  Eigen::Vector3d pos_enu = Eigen::Vector3d::Zero();   // hub, m
  Eigen::Vector3d vel_enu = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_enu = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_nb = Eigen::Matrix3d::Identity();  // body FRD -> NED
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();   // body angular velocity, rad/s
  Eigen::Vector3d omega_dot_b = Eigen::Vector3d::Zero();
};

// ENU <-> NED vectors.
inline Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
inline Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }

class FlightModel {
 public:
  static constexpr double kStepS = 0.001;

  // Throws std::invalid_argument if the flown positions leave free space or exceed the speed limit.
  FlightModel(const SimConfig& config, const World& world);
  double duration_s() const { return duration_s_; }
  // State at t; t must not be earlier than the previous query's integration step (queries come in
  // time order).
  FlightState state_at(double t_s);
  // Commanded rate, Hz (pure function of time).
  double command_hz(double t_s) const;
  // Hub position, velocity, acceleration (ENU) and whether airborne (pure functions of time).
  void translation(double t_s, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a, bool& airborne) const;
  // First scenario instant at altitude, and the path (if any) with its time offset.
  double hover_start_s() const { return hover_start_s_; }

 private:
  // The slowly varying part of the state at an instant.
  struct Slow {
    Eigen::Vector3d p, v, a, theta, theta_dot, theta_ddot;
    double command_hz;
  };
  Slow slow_at(double t_s) const;
  void step();
  double envelope(double t_s) const;  // 0 on the ground, 1 at altitude, smooth in between
  void check_positions(const World& world) const;

  SimConfig cfg_;
  Rng rng_;
  std::optional<RateProfile> rate_profile_;
  std::optional<PathProfile> path_;
  double path_offset_s_ = 0.0;        // path time = t - path_offset_s_
  Eigen::Vector2d start_xy_ = Eigen::Vector2d::Zero();
  double duration_s_ = 0.0;
  double liftoff_s_ = 0.0, hover_start_s_ = 0.0, descent_start_s_ = 0.0, landing_s_ = 0.0;
  double tau_s_ = 0.6;
  SmoothNoise rate_noise_, drift_x_, drift_y_, tilt_n_, tilt_e_;
  // Integration step [t0, t0 + kStepS]: rate and spin angle at both ends.
  double t0_ = 0.0, w0_ = 0.0, w1_ = 0.0, psi0_ = 0.0;
  Slow slow0_{}, slow1_{};
};

}  // namespace flydar::sim
