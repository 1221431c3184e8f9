#include "flydar/slam/correlative_matcher.hpp"

#include <algorithm>
#include <cmath>

namespace flydar::slam {

double angular_step_for(const PointCloud& points, double resolution_m) {
  double max_range = 0.0;
  for (const auto& p : points) max_range = std::max(max_range, static_cast<double>(p.norm()));
  if (max_range < resolution_m) return 0.1;
  return std::acos(1.0 - resolution_m * resolution_m / (2.0 * max_range * max_range));
}

MatchResult correlative_match(const ProbabilityGrid& grid, const Rigid2& prediction, const PointCloud& points,
                              const CorrelativeOptions& options) {
  MatchResult best;
  if (points.empty()) return best;
  const double res = grid.resolution();
  const double step = std::max(angular_step_for(points, res), options.min_angular_step_rad);
  const int n_angles = static_cast<int>(std::ceil(options.angular_window_rad / step));
  const int n_linear = static_cast<int>(std::ceil(options.linear_window_m / res));
  const auto& table = value_to_probability_table();
  const double inv_n = 1.0 / static_cast<double>(points.size());
  std::vector<Eigen::Array2i> discrete(points.size());
  // Translation penalties, per offset.
  const int side = 2 * n_linear + 1;
  std::vector<double> linear_penalty(static_cast<std::size_t>(side) * side);
  for (int dy = -n_linear; dy <= n_linear; ++dy) {
    for (int dx = -n_linear; dx <= n_linear; ++dx) {
      linear_penalty[static_cast<std::size_t>(dy + n_linear) * side + (dx + n_linear)] =
          options.translation_cost * res * std::hypot(dx, dy);
    }
  }
  best.score = -1.0;
  double best_weighted = -1.0;
  for (int a = -n_angles; a <= n_angles; ++a) {
    const double dtheta = a * step;
    const Rigid2 rotated{prediction.x, prediction.y, prediction.theta + dtheta};
    for (std::size_t i = 0; i < points.size(); ++i) {
      discrete[i] = grid.cell_of((rotated * points[i].cast<double>()).cast<float>());
    }
    for (int dy = -n_linear; dy <= n_linear; ++dy) {
      for (int dx = -n_linear; dx <= n_linear; ++dx) {
        float sum = 0.0f;
        for (const auto& c : discrete) {
          const int x = c.x() + dx, y = c.y() + dy;
          sum += table[grid.value(x, y)];  // unknown (also beyond the grid): kMinProbability
        }
        const double score = static_cast<double>(sum) * inv_n;
        if (score <= best_weighted) continue;  // the penalty only lowers it
        const double penalty = linear_penalty[static_cast<std::size_t>(dy + n_linear) * side + (dx + n_linear)] +
                               options.rotation_cost * std::abs(dtheta);
        const double weighted = score * std::exp(-penalty * penalty);
        if (weighted > best_weighted) {
          best_weighted = weighted;
          best.score = score;
          best.pose = {prediction.x + dx * res, prediction.y + dy * res, normalize_angle(prediction.theta + dtheta)};
        }
      }
    }
  }
  best.ok = true;
  return best;
}

}  // namespace flydar::slam
