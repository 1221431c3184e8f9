#include "flydar/slam/pose_graph_optimizer.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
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
  RelativePoseCost(const Rigid2& z, double wt, double wr, const std::array<double, 3>& l)
      : z_(z), wt_(wt), wr_(wr), l_(l), isotropic_(l[0] == 1.0 && l[1] == 0.0 && l[2] == 1.0) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const T c = cos(a[2]), s = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T ex = c * dx + s * dy - T(z_.x);
    const T ey = -s * dx + c * dy - T(z_.y);
    if (isotropic_) {
      r[0] = T(wt_) * ex;
      r[1] = T(wt_) * ey;
    } else {
      r[0] = T(wt_) * (T(l_[0]) * ex + T(l_[1]) * ey);
      r[1] = T(wt_) * (T(l_[1]) * ex + T(l_[2]) * ey);
    }
    r[2] = T(wr_) * wrap(b[2] - a[2] - T(z_.theta));
    return true;
  }
  Rigid2 z_;
  double wt_, wr_;
  std::array<double, 3> l_;
  bool isotropic_;
};

}  // namespace

std::array<double, 3> normalised_sqrt_information(const std::array<double, 3>& information, double theta, double floor) {
  const std::array<double, 3> identity{1.0, 0.0, 1.0};
  if (!(floor > 0.0) || floor >= 1.0) return identity;
  for (double v : information)
    if (!std::isfinite(v)) return identity;
  Eigen::Matrix2d info;
  info << information[0], information[1], information[1], information[2];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(info);
  const double largest = eig.eigenvalues()(1);
  if (!(largest > 0.0)) return identity;
  Eigen::Vector2d root;
  for (int i = 0; i < 2; ++i) root(i) = std::sqrt(std::clamp(eig.eigenvalues()(i) / largest, floor, 1.0));
  const Eigen::Matrix2d L = eig.eigenvectors() * root.asDiagonal() * eig.eigenvectors().transpose();
  // Into the residual's frame: R^T L R, R the rotation by theta.
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  const Eigen::Matrix2d La = R.transpose() * L * R;
  return {La(0, 0), 0.5 * (La(0, 1) + La(1, 0)), La(1, 1)};
}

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
        new RelativePoseCost(c.T_a_b, c.translation_weight, c.rotation_weight, c.translation_sqrt_information));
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
