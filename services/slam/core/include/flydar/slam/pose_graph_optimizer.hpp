#pragma once
// Sparse pose adjustment over the poses of nodes (scans) and submaps (Konolige et al., "Efficient
// Sparse Pose Adjustment for 2D Mapping", IROS 2010; the global optimisation of Hess et al., ICRA
// 2016, section V.A): every constraint is a measured relative pose T_a_b between two poses, with
// residual (w_t * (R_a^T (t_b - t_a) - t_ab), w_r * wrap(theta_b - theta_a - theta_ab)), loop
// closures under a Huber loss so that a false loop cannot pull the map apart. Solved with Ceres
// (sparse normal Cholesky, one thread, deterministic). The first submap is held fixed.
#include <array>
#include <vector>

#include "flydar/slam/rigid2.hpp"

namespace flydar::slam {

struct RelativeConstraint {
  enum class Kind { SubmapNode, NodeNode };
  Kind kind = Kind::SubmapNode;
  int a = 0;  // submap index (SubmapNode) or node index (NodeNode)
  int b = 0;  // node index
  Rigid2 T_a_b;
  double translation_weight = 1.0;
  double rotation_weight = 1.0;
  double huber_scale = 0.0;  // > 0: Huber loss with this scale
  // The translation residual (frame a) is multiplied by this symmetric matrix (xx, xy, yy) before
  // translation_weight: the square root of the measurement's normalised information, so that a
  // match along a corridor pulls weakly along it. Identity: isotropic.
  std::array<double, 3> translation_sqrt_information{1.0, 0.0, 1.0};
};

// The square root of `information` (symmetric, xx xy yy, in the frame F it was measured in)
// divided by its largest eigenvalue, each eigenvalue at least `floor`, expressed in the residual's
// frame, whose rotation in F is `theta`. Identity when the information is zero or not finite, or
// the floor is not in (0, 1).
std::array<double, 3> normalised_sqrt_information(const std::array<double, 3>& information, double theta, double floor);

struct OptimizerSummary {
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

// Optimises `submaps` and `nodes` in place.
OptimizerSummary optimize_pose_graph(std::vector<Rigid2>& submaps, std::vector<Rigid2>& nodes,
                                     const std::vector<RelativeConstraint>& constraints, int max_iterations);

}  // namespace flydar::slam
