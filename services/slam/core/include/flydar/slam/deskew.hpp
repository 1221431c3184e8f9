#pragma once
// Motion de-skew of a scan measured while the sensor moves (a Flydar revolution takes ~0.17 s):
// each point is in the sensor frame of its own measurement time; with the sensor's velocity
// assumed constant over the scan (a body-frame twist, the constant-velocity model of the local
// tracker), the point is moved into the sensor frame at the scan's stamp:
//   p_stamp = exp(xi * t) * p_t,  t = the point's time relative to the stamp (<= 0),
// exp the SE(2) exponential map (e.g. Barfoot, "State Estimation for Robotics", 2017, sec. 7.1;
// the same correction as motion compensation in LOAM, Zhang & Singh, RSS 2014, with a constant
// velocity instead of an IMU). Points without times (instantaneous scans) are left unchanged.
#include "flydar/slam/rigid2.hpp"
#include "flydar/slam/scan.hpp"

namespace flydar::slam {

// Constant velocity in the sensor frame: linear m/s along the sensor's x and y, angular rad/s CCW.
struct Twist2 {
  double vx_m_s = 0.0;
  double vy_m_s = 0.0;
  double omega_rad_s = 0.0;
};

// The motion over `t_s` seconds at constant twist (SE(2) exponential): T_start_end.
Rigid2 twist_motion(const Twist2& twist, double t_s);
// The constant twist that moves from `from` to `to` in `dt_s` seconds (SE(2) logarithm / dt).
// dt_s must be > 0.
Twist2 twist_between(const Rigid2& from, const Rigid2& to, double dt_s);

// The points of `data` moved into the sensor frame at the scan's stamp; the result carries no times.
// Returns `data` unchanged (times dropped) when it has none.
RangeData deskew(const RangeData& data, const Twist2& twist);

}  // namespace flydar::slam
