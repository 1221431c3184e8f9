#pragma once
// Angle conventions of the contract (see idl/Rate.idl and idl/Scan.idl):
//  - compass heading psi: body +x from magnetic north, clockwise seen from above (about FRD z), [0, 2 pi);
//  - scan / map angle alpha: direction in the ENU frame (x magnetic east, y magnetic north), CCW from east.
// A beam at compass heading psi points at alpha = pi/2 - psi.
#include <cmath>
#include <numbers>

namespace flydar {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Wraps to [0, 2 pi).
inline double wrap_2pi(double a) {
  double r = std::fmod(a, kTwoPi);
  if (r < 0) r += kTwoPi;
  return r >= kTwoPi ? 0.0 : r;
}
// Wraps to (-pi, pi].
inline double wrap_pi(double a) {
  double r = wrap_2pi(a + kPi) - kPi;
  return r <= -kPi ? r + kTwoPi : r;
}
// Compass heading (clockwise from north) -> ENU angle (CCW from east), in (-pi, pi].
inline double compass_to_enu(double psi) { return wrap_pi(kPi / 2.0 - psi); }
// ENU angle -> compass heading in [0, 2 pi).
inline double enu_to_compass(double alpha) { return wrap_2pi(kPi / 2.0 - alpha); }

inline double deg_to_rad(double d) { return d * kPi / 180.0; }
inline double rad_to_deg(double r) { return r * 180.0 / kPi; }
inline double hz_to_rad_s(double hz) { return hz * kTwoPi; }
inline double rad_s_to_hz(double w) { return w / kTwoPi; }

}  // namespace flydar
