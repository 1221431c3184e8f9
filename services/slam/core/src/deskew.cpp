#include "flydar/slam/deskew.hpp"

#include <cmath>

namespace flydar::slam {
namespace {

// sin(x)/x and (1 - cos(x))/x, with their series near 0.
double sinc(double x) { return std::abs(x) < 1e-6 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }
double cosc(double x) { return std::abs(x) < 1e-6 ? x / 2.0 : (1.0 - std::cos(x)) / x; }

PointCloud moved(const PointCloud& points, const std::vector<float>& times_s, const Twist2& twist) {
  if (times_s.size() != points.size()) return points;
  PointCloud out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Rigid2 T_stamp_t = twist_motion(twist, static_cast<double>(times_s[i]));
    out.push_back((T_stamp_t * points[i].cast<double>()).cast<float>());
  }
  return out;
}

}  // namespace

Rigid2 twist_motion(const Twist2& twist, double t_s) {
  const double th = twist.omega_rad_s * t_s;
  const double vx = twist.vx_m_s * t_s, vy = twist.vy_m_s * t_s;
  const double a = sinc(th), b = cosc(th);
  return {a * vx - b * vy, b * vx + a * vy, normalize_angle(th)};
}

Twist2 twist_between(const Rigid2& from, const Rigid2& to, double dt_s) {
  const Rigid2 d = from.inverse() * to;
  // Invert [a -b; b a] * v = (x, y): its determinant is a^2 + b^2 (> 0 for |theta| < 2 pi).
  const double a = sinc(d.theta), b = cosc(d.theta), det = a * a + b * b;
  const double vx = (a * d.x + b * d.y) / det, vy = (-b * d.x + a * d.y) / det;
  return {vx / dt_s, vy / dt_s, d.theta / dt_s};
}

RangeData deskew(const RangeData& data, const Twist2& twist) {
  RangeData out;
  out.returns = moved(data.returns, data.return_times_s, twist);
  out.misses = moved(data.misses, data.miss_times_s, twist);
  return out;
}

}  // namespace flydar::slam
