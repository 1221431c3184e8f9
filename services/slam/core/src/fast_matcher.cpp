#include "flydar/slam/fast_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace flydar::slam {
namespace {

std::uint8_t to_byte(float p, float floor) {
  return static_cast<std::uint8_t>(std::lround(255.0f * std::max(p - floor, 0.0f) / (kMaxProbability - floor)));
}

}  // namespace

FastMatcher::FastMatcher(const ProbabilityGrid& grid, int depth, float floor, float unknown)
    : resolution_(grid.resolution()), floor_(std::clamp(floor, kMinProbability, kMaxProbability - 0.01f)), origin_(grid.origin()), width_(grid.width()), height_(grid.height()) {
  // The base level: the box of observed cells when never-observed ones score 0 (a young submap's
  // grid, grown by doubling, is mostly unobserved), else the whole grid.
  const std::uint8_t unknown_byte = to_byte(unknown, floor_);
  int x0 = 0, y0 = 0, x1 = width_ - 1, y1 = height_ - 1;
  if (unknown_byte == 0) {
    const ProbabilityGrid::Box stored = grid.stored_box();
    x0 = width_, y0 = height_, x1 = -1, y1 = -1;
    for (int y = stored.y0; y <= stored.y1; ++y) {
      const std::uint16_t* row = grid.values().data() + grid.index(stored.x0, y);
      for (int x = stored.x0; x <= stored.x1; ++x) {
        if (row[x - stored.x0] == kUnknownValue) continue;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
    if (x1 < x0) x0 = y0 = 0, x1 = y1 = -1;  // nothing observed: empty levels score 0 everywhere
  }
  Level base;
  base.offset_x = -x0;
  base.offset_y = -y0;
  base.width = x1 - x0 + 1;
  base.height = y1 - y0 + 1;
  base.cells.resize(static_cast<std::size_t>(base.width) * static_cast<std::size_t>(base.height));
  for (int y = 0; y < base.height; ++y) {
    for (int x = 0; x < base.width; ++x) {
      const std::uint16_t v = grid.value(x0 + x, y0 + y);
      base.cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(base.width) + static_cast<std::size_t>(x)] =
          v == kUnknownValue ? unknown_byte : to_byte(value_to_probability(v), floor_);
    }
  }
  levels_.push_back(std::move(base));
  // Level h from level h-1: max of four blocks of 2^(h-1) cells (a block starting at x covers
  // cells x .. x + 2^h - 1, so the level grows by 2^(h-1) on the low side).
  for (int h = 1; h < depth; ++h) {
    const Level& prev = levels_.back();
    const int half = 1 << (h - 1);
    Level next;
    next.offset_x = prev.offset_x + half;
    next.offset_y = prev.offset_y + half;
    next.width = prev.width > 0 ? prev.width + half : 0;
    next.height = prev.height > 0 ? prev.height + half : 0;
    next.cells.resize(static_cast<std::size_t>(next.width) * static_cast<std::size_t>(next.height));
    for (int y = 0; y < next.height; ++y) {
      const int gy = y - next.offset_y;  // grid coordinates
      for (int x = 0; x < next.width; ++x) {
        const int gx = x - next.offset_x;
        const int m = std::max(std::max(prev.at(gx, gy), prev.at(gx + half, gy)),
                               std::max(prev.at(gx, gy + half), prev.at(gx + half, gy + half)));
        next.cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(next.width) + static_cast<std::size_t>(x)] =
            static_cast<std::uint8_t>(m);
      }
    }
    levels_.push_back(std::move(next));
  }
}

std::size_t FastMatcher::memory_bytes() const {
  std::size_t n = 0;
  for (const auto& l : levels_) n += l.cells.capacity();
  return n;
}

float FastMatcher::score(const Level& level, const std::vector<Eigen::Array2i>& scan, int dx, int dy) const {
  int sum = 0;
  for (const auto& c : scan) sum += level.at(c.x() + dx, c.y() + dy);
  return static_cast<float>(sum) / (255.0f * static_cast<float>(scan.size()));
}

MatchResult FastMatcher::match(const Rigid2& initial, const PointCloud& points, const FastMatchOptions& options) const {
  return search(initial, points, options);
}

MatchResult FastMatcher::match_full(const PointCloud& points, double min_score) const {
  const Eigen::Vector2d center = origin_ + 0.5 * resolution_ * Eigen::Vector2d(width_, height_);
  const double window = 0.5 * resolution_ * std::max(width_, height_);
  FastMatchOptions options;
  options.linear_window_m = window;
  options.angular_window_rad = std::numbers::pi;
  options.min_score = min_score;
  return search(Rigid2{center.x(), center.y(), 0.0}, points, options);
}

MatchResult FastMatcher::search(const Rigid2& initial, const PointCloud& points, const FastMatchOptions& options) const {
  const double linear_window_m = options.linear_window_m, angular_window_rad = options.angular_window_rad;
  const double min_score = options.min_score, min_step = options.min_angular_step_rad;
  MatchResult result;
  if (points.empty() || levels_.empty()) return result;
  const double step = std::max(angular_step_for(points, resolution_), min_step);
  const int n_angles = static_cast<int>(std::ceil(angular_window_rad / step));
  const int n_linear = static_cast<int>(std::ceil(linear_window_m / resolution_));
  const int top = static_cast<int>(levels_.size()) - 1;
  const double inv = 1.0 / resolution_;

  // Rotated scans in grid cells, for the initial translation.
  std::vector<std::vector<Eigen::Array2i>> scans;
  std::vector<double> angles;
  const int last_angle = angular_window_rad >= std::numbers::pi ? n_angles - 1 : n_angles;  // no duplicate at +-pi
  for (int a = -n_angles; a <= last_angle; ++a) {
    const double theta = initial.theta + a * step;
    const Rigid2 pose{initial.x, initial.y, theta};
    std::vector<Eigen::Array2i> scan(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d w = pose * points[i].cast<double>();
      scan[i] = {static_cast<int>(std::floor((w.x() - origin_.x()) * inv)),
                 static_cast<int>(std::floor((w.y() - origin_.y()) * inv))};
    }
    scans.push_back(std::move(scan));
    angles.push_back(theta);
  }

  // Prior weight of the block of 2^h x 2^h offsets starting at (dx, dy): its offset nearest to 0.
  const bool penalised = options.translation_cost > 0.0 || options.rotation_cost > 0.0;
  auto nearest = [&](int d, int h) {
    const int last = std::min(d + (1 << h) - 1, n_linear);
    return d > 0 ? d : (last < 0 ? -last : 0);
  };
  auto weight = [&](int a, int dx, int dy, int h) {
    if (!penalised) return 1.0f;
    const double t = resolution_ * std::hypot(nearest(dx, h), nearest(dy, h));
    const double c = options.translation_cost * t + options.rotation_cost * std::abs(angles[a] - initial.theta);
    return static_cast<float>(std::exp(-c * c));
  };
  auto bounded = [&](int a, int dx, int dy, int h) -> Candidate {
    return {a, dx, dy, weight(a, dx, dy, h) * score(levels_[h], scans[a], dx, dy)};
  };

  // Lowest-resolution candidates: blocks of 2^top translations covering the window.
  const int block = 1 << top;
  std::vector<Candidate> candidates;
  for (int a = 0; a < static_cast<int>(scans.size()); ++a) {
    for (int dy = -n_linear; dy <= n_linear; dy += block) {
      for (int dx = -n_linear; dx <= n_linear; dx += block) {
        candidates.push_back(bounded(a, dx, dy, top));
      }
    }
  }
  auto by_score = [](const Candidate& l, const Candidate& r) {
    if (l.score != r.score) return l.score > r.score;
    if (l.angle != r.angle) return l.angle < r.angle;
    return l.dx != r.dx ? l.dx < r.dx : l.dy < r.dy;
  };
  std::sort(candidates.begin(), candidates.end(), by_score);

  const auto normalized_min = static_cast<float>((min_score - double{floor_}) / double{kMaxProbability - floor_});
  Candidate best{0, 0, 0, normalized_min};
  bool found = false;
  std::function<void(const std::vector<Candidate>&, int)> expand = [&](const std::vector<Candidate>& list, int h) {
    for (const Candidate& c : list) {
      if (c.score <= best.score) break;  // sorted: nothing better below
      if (h == 0) {
        best = c;
        found = true;
        continue;
      }
      const int half = 1 << (h - 1);
      std::vector<Candidate> children;
      children.reserve(4);
      for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
          const int dx = c.dx + i * half, dy = c.dy + j * half;
          if (dx > n_linear || dy > n_linear) continue;
          children.push_back(bounded(c.angle, dx, dy, h - 1));
        }
      }
      std::sort(children.begin(), children.end(), by_score);
      expand(children, h - 1);
    }
  };
  expand(candidates, top);
  if (!found) return result;
  result.ok = true;
  result.score = floor_ + score(levels_[0], scans[best.angle], best.dx, best.dy) * (kMaxProbability - floor_);
  result.pose = {initial.x + best.dx * resolution_, initial.y + best.dy * resolution_, normalize_angle(angles[best.angle])};
  return result;
}

}  // namespace flydar::slam
