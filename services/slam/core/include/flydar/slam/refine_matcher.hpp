#pragma once
// Continuous scan-to-grid refinement: Levenberg-Marquardt on the pose (x, y, theta) minimising
//   sum_i (w_occ / sqrt(N) * (1 - P(T p_i)))^2 + w_t^2 |t - t_prior|^2 + w_r^2 (theta - theta_prior)^2
// where P is the grid's probability interpolated bicubically (Catmull-Rom over cell centres), the
// cost of Hess et al., ICRA 2016, section V (their Ceres scan matcher), solved here with analytic
// derivatives in a few microseconds per iteration.
#include "flydar/slam/correlative_matcher.hpp"
#include "flydar/slam/grid.hpp"
#include "flydar/slam/scan.hpp"

namespace flydar::slam {

struct RefineOptions {
  double occupied_weight = 1.0;
  double translation_weight = 1.0;   // pull towards the prior translation, 1/m
  double rotation_weight = 1.0;      // pull towards the prior angle, 1/rad
  int max_iterations = 20;
  float unknown_probability = kMinProbability;  // what never-observed cells count as
};

// Probability at a point (m, grid frame), bicubically interpolated, and its gradient (1/m).
// Never-observed cells count as `unknown`.
float interpolate_probability(const ProbabilityGrid& grid, double x, double y, double* dpdx = nullptr,
                              double* dpdy = nullptr, float unknown = kMinProbability);

// Refines `start` (T_grid_sensor); the prior is `prior`. result.score is the mean interpolated
// probability at the final pose.
MatchResult refine_match(const ProbabilityGrid& grid, const Rigid2& prior, const Rigid2& start,
                         const PointCloud& points, const RefineOptions& options);

}  // namespace flydar::slam
