#include "flydar/sim/profiles.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "flydar/common/config.hpp"

namespace flydar::sim {
namespace {

bool parse_double(const std::string& text, double& out) {
  std::size_t b = text.find_first_not_of(" \t\r");
  std::size_t e = text.find_last_not_of(" \t\r");
  if (b == std::string::npos) return false;
  const std::string s = text.substr(b, e - b + 1);
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno == 0 && std::isfinite(out);
}

}  // namespace

std::vector<std::vector<double>> read_numeric_csv(const std::string& path, std::size_t columns) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", 0, "cannot be opened");
  std::vector<std::vector<double>> rows;
  std::string line;
  int line_no = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string field;
    bool numeric = true;
    while (std::getline(ss, field, ',')) {
      double v = 0.0;
      if (!parse_double(field, v)) numeric = false;
      row.push_back(v);
    }
    if (!numeric) {
      if (header_allowed) {
        header_allowed = false;
        continue;
      }
      throw ConfigError(path, "", line_no, "expected " + std::to_string(columns) + " numbers: '" + line + "'");
    }
    header_allowed = false;
    if (row.size() != columns) {
      throw ConfigError(path, "", line_no,
                        "expected " + std::to_string(columns) + " columns, got " + std::to_string(row.size()));
    }
    if (!rows.empty() && !(row[0] > rows.back()[0])) throw ConfigError(path, "", line_no, "time must increase");
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw ConfigError(path, "", 0, "contains no samples");
  return rows;
}

// ---- RateProfile ----
RateProfile::RateProfile(std::vector<Point> points) : points_(std::move(points)) {
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (points_[i].t_s < points_[i - 1].t_s) throw std::invalid_argument("rate profile: time must not decrease");
  }
}

RateProfile RateProfile::load_csv(const std::string& path) {
  std::vector<Point> pts;
  for (const auto& r : read_numeric_csv(path, 2)) pts.push_back({r[0], r[1]});
  return RateProfile(std::move(pts));
}

double RateProfile::at(double t) const {
  if (points_.empty()) return 0.0;
  if (t <= points_.front().t_s) return points_.front().rate_hz;
  if (t >= points_.back().t_s) return points_.back().rate_hz;
  // Last point with t_s <= t (for a step, the later of two equal times wins).
  auto it = std::upper_bound(points_.begin(), points_.end(), t, [](double v, const Point& p) { return v < p.t_s; });
  const Point& b = *it;
  const Point& a = *(it - 1);
  if (b.t_s <= a.t_s) return b.rate_hz;
  const double f = (t - a.t_s) / (b.t_s - a.t_s);
  return a.rate_hz + f * (b.rate_hz - a.rate_hz);
}

// ---- PathProfile ----
PathProfile::PathProfile(std::vector<Point> points) : points_(std::move(points)) {
  if (points_.empty()) throw std::invalid_argument("path: no points");
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (!(points_[i].t_s > points_[i - 1].t_s)) throw std::invalid_argument("path: time must increase");
  }
  const std::size_t n = points_.size();
  tangents_.assign(n, Eigen::Vector2d::Zero());
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Point& a = points_[i - 1];
    const Point& b = points_[i + 1];
    tangents_[i] = Eigen::Vector2d(b.x_m - a.x_m, b.y_m - a.y_m) / (b.t_s - a.t_s);
  }
}

PathProfile PathProfile::load_csv(const std::string& path) {
  std::vector<Point> pts;
  for (const auto& r : read_numeric_csv(path, 3)) pts.push_back({r[0], r[1], r[2]});
  return PathProfile(std::move(pts));
}

void PathProfile::at(double t, Eigen::Vector2d& p, Eigen::Vector2d& v, Eigen::Vector2d& a) const {
  v.setZero();
  a.setZero();
  if (t <= points_.front().t_s || points_.size() == 1) {
    p = {points_.front().x_m, points_.front().y_m};
    return;
  }
  if (t >= points_.back().t_s) {
    p = {points_.back().x_m, points_.back().y_m};
    return;
  }
  auto it = std::upper_bound(points_.begin(), points_.end(), t, [](double x, const Point& q) { return x < q.t_s; });
  const std::size_t i = static_cast<std::size_t>(it - points_.begin()) - 1;
  const Point& P0 = points_[i];
  const Point& P1 = points_[i + 1];
  const double h = P1.t_s - P0.t_s;
  const double s = (t - P0.t_s) / h;
  const Eigen::Vector2d p0(P0.x_m, P0.y_m), p1(P1.x_m, P1.y_m);
  const Eigen::Vector2d m0 = tangents_[i] * h, m1 = tangents_[i + 1] * h;
  const double s2 = s * s, s3 = s2 * s;
  // Cubic Hermite basis and its derivatives.
  p = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  v = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / h;
  a = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1) / (h * h);
}

Eigen::Vector2d PathProfile::position(double t) const {
  Eigen::Vector2d p, v, a;
  at(t, p, v, a);
  return p;
}

double PathProfile::max_speed_m_s(double dt) const {
  double best = 0.0;
  Eigen::Vector2d p, v, a;
  for (double t = start_s(); t <= end_s(); t += dt) {
    at(t, p, v, a);
    best = std::max(best, v.norm());
  }
  return best;
}

}  // namespace flydar::sim
