#pragma once
// Test helper: a small 2D world of line segments and a ray caster that makes scans from it
// (uniform or Flydar-like non-uniform angles), with optional Gaussian range noise.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "flydar/slam/deskew.hpp"
#include "flydar/slam/range_inserter.hpp"
#include "flydar/slam/scan.hpp"

namespace flydar::slam::test {

struct Segment {
  Eigen::Vector2d a, b;
};

// Moves every segment off the 5 cm cell edges, so that walls do not all start exactly on a cell
// boundary.
inline void off_cell_edges(std::vector<Segment>& world) {
  for (auto& seg : world) {
    seg.a += Eigen::Vector2d(0.0123, 0.0217);
    seg.b += Eigen::Vector2d(0.0123, 0.0217);
  }
}

// A 16 m x 10 m room with an inner wall, pillars and boxes: structure in every direction.
inline std::vector<Segment> make_room() {
  std::vector<Segment> s;
  auto box = [&](double x0, double y0, double x1, double y1) {
    s.push_back({{x0, y0}, {x1, y0}});
    s.push_back({{x1, y0}, {x1, y1}});
    s.push_back({{x1, y1}, {x0, y1}});
    s.push_back({{x0, y1}, {x0, y0}});
  };
  box(-8, -5, 8, 5);
  s.push_back({{-2, -5}, {-2, 1}});   // inner wall with a door at the top
  s.push_back({{3, 5}, {3, 0}});
  box(-6, 2, -5.4, 2.6);
  box(5, -3.5, 6.2, -2.9);
  box(0.5, -2, 1.0, -1.5);
  s.push_back({{-7, -3}, {-4, -4}});  // slanted wall
  s.push_back({{5, 3}, {7, 4.5}});
  off_cell_edges(s);
  return s;
}

// Distance from `p` to the nearest segment of `world` (inf for an empty world).
inline double wall_distance_m(const std::vector<Segment>& world, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : world) {
    const Eigen::Vector2d e = s.b - s.a;
    const double u = std::clamp((p - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (s.a + u * e - p).norm());
  }
  return best;
}

// Range from `origin` along `angle` to the nearest segment (inf if none).
inline double cast_ray(const std::vector<Segment>& world, const Eigen::Vector2d& origin, double angle) {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : world) {
    const Eigen::Vector2d e = s.b - s.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Eigen::Vector2d w = s.a - origin;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den;
    const double u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t > 1e-9 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best;
}

struct ScanOptions {
  int beams = 360;
  double fov_rad = 2.0 * std::numbers::pi;
  bool non_uniform = false;  // Flydar-like: angles jittered and spacing varying over the turn
  double noise_m = 0.0;
  float range_max_m = 30.0f;
};

inline Scan make_scan(const std::vector<Segment>& world, const Rigid2& pose, std::int64_t stamp_ns,
                      const ScanOptions& o, std::mt19937& rng) {
  Scan scan;
  scan.stamp_ns = stamp_ns;
  scan.range_max_m = o.range_max_m;
  std::normal_distribution<double> noise(0.0, o.noise_m > 0 ? o.noise_m : 1.0);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (int i = 0; i < o.beams; ++i) {
    double u = static_cast<double>(i) / o.beams;
    if (o.non_uniform) u += 0.02 * std::sin(2.0 * std::numbers::pi * u) + jitter(rng) / o.beams;
    const double a = -0.5 * o.fov_rad + u * o.fov_rad;
    double r = cast_ray(world, pose.translation(), pose.theta + a);
    if (o.noise_m > 0 && std::isfinite(r)) r += noise(rng);
    scan.angles_rad.push_back(static_cast<float>(a));
    scan.ranges_m.push_back(std::isfinite(r) && r < static_cast<double>(o.range_max_m) ? static_cast<float>(r) : o.range_max_m);
  }
  return scan;
}

// A scan measured while the sensor moves at a constant `twist` for `duration_s`, ending at `end_pose`
// at `stamp_ns`: beam i is cast from the pose at its own time (evenly spread over the duration) and
// its point is in the sensor frame of that time; time_offsets_s relative to the stamp (<= 0).
inline Scan make_moving_scan(const std::vector<Segment>& world, const Rigid2& end_pose, const Twist2& twist,
                             double duration_s, std::int64_t stamp_ns, const ScanOptions& o, std::mt19937& rng) {
  Scan scan;
  scan.stamp_ns = stamp_ns;
  scan.range_max_m = o.range_max_m;
  std::normal_distribution<double> noise(0.0, o.noise_m > 0 ? o.noise_m : 1.0);
  for (int i = 0; i < o.beams; ++i) {
    const double u = static_cast<double>(i) / o.beams;
    const double t = -duration_s * (1.0 - u - 1.0 / o.beams);  // the last beam at the stamp
    const Rigid2 pose = end_pose * twist_motion(twist, t);
    const double a = -0.5 * o.fov_rad + u * o.fov_rad;
    double r = cast_ray(world, pose.translation(), pose.theta + a);
    if (o.noise_m > 0 && std::isfinite(r)) r += noise(rng);
    scan.angles_rad.push_back(static_cast<float>(a));
    scan.ranges_m.push_back(std::isfinite(r) && r < static_cast<double>(o.range_max_m) ? static_cast<float>(r) : o.range_max_m);
    scan.time_offsets_s.push_back(static_cast<float>(t));
  }
  return scan;
}

// Returns of a scan as points in the sensor frame.
inline PointCloud points_of(const Scan& scan) {
  PointCloud out;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (scan.ranges_m[i] >= scan.range_max_m) continue;
    out.emplace_back(scan.ranges_m[i] * std::cos(scan.angles_rad[i]), scan.ranges_m[i] * std::sin(scan.angles_rad[i]));
  }
  return out;
}

// A probability grid of the world seen from `poses` (static scans, each inserted three times).
inline ProbabilityGrid map_from(const std::vector<Segment>& world, const std::vector<Rigid2>& poses) {
  ProbabilityGrid grid(0.05, {0.0, 0.0});
  const RangeInserter inserter(0.55f, 0.49f);
  std::mt19937 rng(1);
  for (const Rigid2& pose : poses) {
    const Scan s = make_scan(world, pose, 0, {}, rng);
    PointCloud local;
    for (const auto& p : points_of(s)) local.push_back((pose * p.cast<double>()).cast<float>());
    for (int k = 0; k < 3; ++k) inserter.insert(pose.translation().cast<float>(), local, {}, grid);
  }
  return grid;
}

}  // namespace flydar::slam::test
