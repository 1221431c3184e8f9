#pragma once
// Inputs and outputs of every rate estimator (independent of DDS; the node converts).
//
// Conventions (idl/Rate.idl): heading psi = compass heading of body +x from magnetic north,
// clockwise seen from above (positive about FRD z down); rate = d psi / dt = gyro z when level.
// With the body at heading psi the horizontal Earth field reads m_x = H cos psi, m_y = -H sin psi
// in the body frame, so psi = atan2(-m_y, m_x) for an undistorted magnetometer.
#include <cstdint>
#include <string>

namespace flydar::rate {

// One IMU sample as the estimators need it.
struct ImuInput {
  std::int64_t t_ns = 0;          // IMU sample instant, host clock
  double gyro_z_rad_s = 0;        // body FRD z
  double mag_x = 0, mag_y = 0, mag_z = 0;  // gauss, body FRD: the latest magnetometer reading
  double accel_x = 0, accel_y = 0, accel_z = 0;  // specific force, m/s^2, body FRD
  bool gyro_fresh = true;
  bool accel_fresh = false;
  bool mag_fresh = false;         // a new magnetometer reading since the previous sample, measured
                                  // at an unknown instant within (previous t_ns, t_ns]
  bool gyro_clipped = false;      // the gateway's clipping flag for z
  double gyro_range_rad_s = 0;    // sensor full scale; 0 = use the estimator's configured value
};

enum class State : std::uint8_t { Initialising, Tracking, Lost };
enum class Method : std::uint8_t { Paper, Own };

const char* to_string(State s);
const char* to_string(Method m);

// One estimate per tick.
struct RateOutput {
  std::int64_t t_ns = 0;          // tick instant
  Method method = Method::Own;
  State state = State::Initialising;
  double rate_rad_s = 0;
  double heading_rad = 0;         // [0, 2 pi)
  bool heading_valid = false;
  double gyro_bias_rad_s = 0;     // true rate minus gyro z (paper eq. 8)
  double rate_variance = 0;       // (rad/s)^2
  double heading_variance = 0;    // rad^2
  bool gyro_saturated = false;    // the gyro could not be used (clipped or inverted)
  std::uint32_t revolution = 0;   // magnetic-north crossings since lock
};

}  // namespace flydar::rate
