#include "flydar/slam/pose_graph_optimizer.hpp"

#include <ceres/ceres.h>

#include <array>
#include <numbers>

namespace flydar::slam {
namespace {

template <typename T>
T wrap(T a) {
  const T pi(std::numbers::pi);
  while (a > pi) a -= T(2.0 * std::numbers::pi);
  while (a < -pi) a += T(2.0 * std::numbers::pi);
  return a;
}

struct RelativePoseCost {
  RelativePoseCost(const Rigid2& z, double wt, double wr) : z_(z), wt_(wt), wr_(wr) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const T c = cos(a[2]), s = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    r[0] = T(wt_) * (c * dx + s * dy - T(z_.x));
    r[1] = T(wt_) * (-s * dx + c * dy - T(z_.y));
    r[2] = T(wr_) * wrap(b[2] - a[2] - T(z_.theta));
    return true;
  }
  Rigid2 z_;
  double wt_, wr_;
};

}  // namespace

OptimizerSummary optimize_pose_graph(std::vector<Rigid2>& submaps, std::vector<Rigid2>& nodes,
                                     const std::vector<RelativeConstraint>& constraints, int max_iterations) {
  OptimizerSummary summary;
  if (submaps.empty() || nodes.empty()) return summary;
  std::vector<std::array<double, 3>> s(submaps.size()), n(nodes.size());
  for (std::size_t i = 0; i < submaps.size(); ++i) s[i] = {submaps[i].x, submaps[i].y, submaps[i].theta};
  for (std::size_t i = 0; i < nodes.size(); ++i) n[i] = {nodes[i].x, nodes[i].y, nodes[i].theta};

  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  for (const auto& c : constraints) {
    if (c.b < 0 || c.b >= static_cast<int>(n.size())) continue;
    double* a = nullptr;
    if (c.kind == RelativeConstraint::Kind::SubmapNode) {
      if (c.a < 0 || c.a >= static_cast<int>(s.size())) continue;
      a = s[c.a].data();
    } else {
      if (c.a < 0 || c.a >= static_cast<int>(n.size())) continue;
      a = n[c.a].data();
    }
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 3, 3, 3>(
        new RelativePoseCost(c.T_a_b, c.translation_weight, c.rotation_weight));
    ceres::LossFunction* loss = c.huber_scale > 0.0 ? new ceres::HuberLoss(c.huber_scale) : nullptr;
    problem.AddResidualBlock(cost, loss, a, n[c.b].data());
  }
  if (problem.HasParameterBlock(s[0].data())) problem.SetParameterBlockConstant(s[0].data());

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.max_num_iterations = max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(options, &problem, &ceres_summary);
  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary.iterations = static_cast<int>(ceres_summary.iterations.size());
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;

  for (std::size_t i = 0; i < submaps.size(); ++i) submaps[i] = {s[i][0], s[i][1], normalize_angle(s[i][2])};
  for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i] = {n[i][0], n[i][1], normalize_angle(n[i][2])};
  return summary;
}

}  // namespace flydar::slam
