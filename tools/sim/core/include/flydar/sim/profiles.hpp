#pragma once
// Time profiles read from CSV: a rate command (t_s, rate_hz) and a horizontal path (t_s, x_m, y_m).
//
// CSV: comma-separated numbers, one sample per line, times strictly increasing; blank lines,
// lines starting with '#' and one header line (first line with a non-numeric field) are skipped.
// Errors (missing file, bad number, wrong column count, time not increasing) are ConfigError
// naming the file and line.
#include <Eigen/Core>

#include <string>
#include <vector>

namespace flydar::sim {

// Piecewise-linear rate command; held constant before the first and after the last point.
// A staircase is written as two points at each step time.
class RateProfile {
 public:
  struct Point {
    double t_s;
    double rate_hz;
  };
  RateProfile() = default;
  explicit RateProfile(std::vector<Point> points);  // std::invalid_argument if t not non-decreasing
  static RateProfile load_csv(const std::string& path);
  double at(double t_s) const;
  double end_s() const { return points_.empty() ? 0.0 : points_.back().t_s; }
  bool empty() const { return points_.empty(); }
  const std::vector<Point>& points() const { return points_; }

 private:
  std::vector<Point> points_;
};

// Smooth horizontal path: a cubic Hermite spline through the points with Catmull-Rom tangents
// (zero velocity at both ends); held at the end points outside its time span.
class PathProfile {
 public:
  struct Point {
    double t_s;
    double x_m;
    double y_m;
  };
  PathProfile() = default;
  explicit PathProfile(std::vector<Point> points);  // std::invalid_argument if empty or t not increasing
  static PathProfile load_csv(const std::string& path);
  // Position, velocity and acceleration at t (world ENU x, y).
  void at(double t_s, Eigen::Vector2d& position, Eigen::Vector2d& velocity, Eigen::Vector2d& acceleration) const;
  Eigen::Vector2d position(double t_s) const;
  double start_s() const { return points_.front().t_s; }
  double end_s() const { return points_.back().t_s; }
  double duration_s() const { return end_s() - start_s(); }
  // Largest speed over the path, sampled every dt_s.
  double max_speed_m_s(double dt_s = 0.01) const;
  const std::vector<Point>& points() const { return points_; }

 private:
  std::vector<Point> points_;
  std::vector<Eigen::Vector2d> tangents_;  // m/s at each point
};

// Reads a numeric CSV with `columns` columns (the format above). ConfigError on failure.
std::vector<std::vector<double>> read_numeric_csv(const std::string& path, std::size_t columns);

}  // namespace flydar::sim
