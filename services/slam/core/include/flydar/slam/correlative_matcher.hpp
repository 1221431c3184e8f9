#pragma once
// Real-time correlative scan matching (Olson, "Real-Time Correlative Scan Matching", ICRA 2009;
// the exhaustive variant used online by Hess et al., ICRA 2016): every pose of a small window
// around the prediction, on the grid's cells in translation and on an angular step small enough
// that the farthest point moves at most one cell, is scored by the mean probability of the cells
// the scan's points fall into, weighted by a Gaussian-like penalty on the distance from the
// prediction. Robust to poor predictions; its result seeds the continuous refinement.
#include "flydar/slam/grid.hpp"
#include "flydar/slam/scan.hpp"

namespace flydar::slam {

struct CorrelativeOptions {
  double linear_window_m = 0.1;       // +- around the prediction
  double angular_window_rad = 0.35;   // +- around the prediction
  double min_angular_step_rad = 0.0;  // floor on the angular step
  double translation_cost = 0.1;      // score *= exp(-(translation_cost * |dt| + rotation_cost * |dtheta|)^2)
  double rotation_cost = 0.1;
};

struct MatchResult {
  Rigid2 pose;         // T_grid_sensor
  double score = 0.0;  // mean probability of the points' cells, in [kMinProbability, kMaxProbability]
  bool ok = false;
  // refine_match only: the points' information on the translation at the final pose (the
  // translation block of the Gauss-Newton matrix of the cost without the prior, with the points'
  // normal-balance weights, not marginalised over the rotation; grid frame, symmetric: xx, xy,
  // yy). Zero from the correlative search.
  double information_xx = 0.0, information_xy = 0.0, information_yy = 0.0;
};

// Angular step for which the farthest point of `points` moves by at most `resolution_m`.
double angular_step_for(const PointCloud& points, double resolution_m);

MatchResult correlative_match(const ProbabilityGrid& grid, const Rigid2& prediction, const PointCloud& points,
                              const CorrelativeOptions& options);

}  // namespace flydar::slam
