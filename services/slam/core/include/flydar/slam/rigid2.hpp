#pragma once
// Rigid transforms of the plane, SE(2): T_a_b maps points of frame b into frame a.
// Named by their frames (T_map_scan * p_scan = p_map) so a wrong multiplication reads wrong.
#include <Eigen/Core>

#include <cmath>
#include <numbers>

namespace flydar::slam {

// Wraps an angle to (-pi, pi].
inline double normalize_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}

struct Rigid2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // rad, CCW

  static Rigid2 identity() { return {}; }

  Eigen::Vector2d translation() const { return {x, y}; }
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {c * p.x() - s * p.y() + x, s * p.x() + c * p.y() + y};
  }
  Rigid2 operator*(const Rigid2& b) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {c * b.x - s * b.y + x, s * b.x + c * b.y + y, normalize_angle(theta + b.theta)};
  }
  Rigid2 inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-(c * x + s * y), -(-s * x + c * y), normalize_angle(-theta)};
  }
  double norm() const { return std::hypot(x, y); }
};

}  // namespace flydar::slam
