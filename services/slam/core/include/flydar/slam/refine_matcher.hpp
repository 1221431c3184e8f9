#pragma once
// Continuous scan-to-grid refinement: Levenberg-Marquardt on the pose (x, y, theta) minimising
//   sum_i u_i (w_occ / sqrt(N) * (1 - P(T p_i)))^2 + w_t^2 |t - t_prior|^2 + w_r^2 (theta - theta_prior)^2
// where P is the grid's probability interpolated bicubically (Catmull-Rom over cell centres), the
// cost of Hess et al., ICRA 2016, section V (their Ceres scan matcher), solved here with analytic
// derivatives in a few microseconds per iteration. u_i = 1 unless RefineOptions::normal_balance_max
// weights the points by their surface normals.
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
  // > 0: along a direction of translation where the points carry less than this fraction of the
  // best direction's information (at the start), the prior adds the difference (a corridor).
  double free_direction_floor = 0.0;
  // > 1 (with normals): each point with a normal is weighted by n^T M^-1 n / 2, capped at this,
  // where M is the mean of n n^T over those points, so the few points facing a weak direction (the
  // end wall of a corridor) carry as much information as the many facing the strong one (in a room
  // the weights stay near 1). Points without a normal keep weight 1; the score is unweighted.
  // <= 1: off.
  double normal_balance_max = 0.0;
};

// Probability at a point (m, grid frame), bicubically interpolated, and its gradient (1/m).
// Never-observed cells count as `unknown`.
float interpolate_probability(const ProbabilityGrid& grid, double x, double y, double* dpdx = nullptr,
                              double* dpdy = nullptr, float unknown = kMinProbability);

// Refines `start` (T_grid_sensor); the prior is `prior`. result.score is the mean interpolated
// probability at the final pose; result.information_* the points' information on the translation
// there (MatchResult).
// With `normals` (one per point, sensor frame; zero: none), a point with a normal is scored where
// the pose moves it along its normal only: its motion along its own surface, from where `start` put
// it, is left out. Along a wall the grid's probability changes with how often each cell was seen,
// not with where the wall is, and that gradient pulls a scan towards the most-seen cells (back
// along a corridor, onto its own recent insertions). Across the wall the gradient is geometry.
MatchResult refine_match(const ProbabilityGrid& grid, const Rigid2& prior, const Rigid2& start,
                         const PointCloud& points, const RefineOptions& options, const PointCloud* normals = nullptr);

}  // namespace flydar::slam
