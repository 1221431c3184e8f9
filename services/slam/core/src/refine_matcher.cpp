#include "flydar/slam/refine_matcher.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <vector>

namespace flydar::slam {
namespace {

// Catmull-Rom weights and their derivatives at t in [0, 1) for samples at -1, 0, 1, 2.
inline void cubic_weights(double t, double w[4], double dw[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t + 2 * t2 - t3);
  w[1] = 0.5 * (2 - 5 * t2 + 3 * t3);
  w[2] = 0.5 * (t + 4 * t2 - 3 * t3);
  w[3] = 0.5 * (-t2 + t3);
  dw[0] = 0.5 * (-1 + 4 * t - 3 * t2);
  dw[1] = 0.5 * (-10 * t + 9 * t2);
  dw[2] = 0.5 * (1 + 8 * t - 9 * t2);
  dw[3] = 0.5 * (-2 * t + 3 * t2);
}

}  // namespace

float interpolate_probability(const ProbabilityGrid& grid, double x, double y, double* dpdx, double* dpdy,
                              float unknown) {
  const double inv = 1.0 / grid.resolution();
  // Continuous coordinates with samples at integer positions (cell centres).
  const double u = (x - grid.origin().x()) * inv - 0.5, v = (y - grid.origin().y()) * inv - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
  double wu[4], dwu[4], wv[4], dwv[4];
  cubic_weights(u - fu, wu, dwu);
  cubic_weights(v - fv, wv, dwv);
  const auto& table = value_to_probability_table();
  double f = 0.0, fx = 0.0, fy = 0.0;
  const ProbabilityGrid::Box stored = grid.stored_box();
  const bool inside = iu - 1 >= stored.x0 && iv - 1 >= stored.y0 && iu + 2 <= stored.x1 && iv + 2 <= stored.y1;
  for (int j = 0; j < 4; ++j) {
    double row = 0.0, drow = 0.0;
    for (int i = 0; i < 4; ++i) {
      const int cx = iu - 1 + i, cy = iv - 1 + j;
      const std::uint16_t value = inside ? grid.values()[grid.index(cx, cy)] : grid.value(cx, cy);
      const double p = value == kUnknownValue ? double{unknown} : double{table[value]};
      row += wu[i] * p;
      drow += dwu[i] * p;
    }
    f += wv[j] * row;
    fx += wv[j] * drow;
    fy += dwv[j] * row;
  }
  if (dpdx) *dpdx = fx * inv;
  if (dpdy) *dpdy = fy * inv;
  return static_cast<float>(f);
}

MatchResult refine_match(const ProbabilityGrid& grid, const Rigid2& prior, const Rigid2& start,
                         const PointCloud& points, const RefineOptions& options, const PointCloud* normals) {
  MatchResult result;
  result.pose = start;
  if (points.empty()) return result;
  if (normals && normals->size() != points.size()) normals = nullptr;
  // Per point with a normal: its position at `start` and its normal there (grid frame).
  std::vector<Eigen::Vector2d> anchor, normal;
  if (normals) {
    anchor.resize(points.size());
    normal.resize(points.size());
    const double c0 = std::cos(start.theta), s0 = std::sin(start.theta);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d n = (*normals)[i].cast<double>();
      anchor[i] = start * points[i].cast<double>();
      normal[i] = Eigen::Vector2d(c0 * n.x() - s0 * n.y(), s0 * n.x() + c0 * n.y());
    }
  }
  // Per point: the square root of its weight in the cost (normal_balance_max).
  std::vector<double> point_scale;
  if (normals && options.normal_balance_max > 1.0) {
    Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
    int count = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      if (normal[i].squaredNorm() > 0.5) {
        M += normal[i] * normal[i].transpose();
        ++count;
      }
    // Normals all one way (a single wall): nothing to balance against.
    if (count >= 2 && M.determinant() > 1e-6 * count * count) {
      const Eigen::Matrix2d Minv = (M / count).inverse();
      point_scale.assign(points.size(), 1.0);
      for (std::size_t i = 0; i < points.size(); ++i)
        if (normal[i].squaredNorm() > 0.5)
          point_scale[i] = std::sqrt(std::min(options.normal_balance_max, 0.5 * normal[i].dot(Minv * normal[i])));
    }
  }
  const double s = options.occupied_weight / std::sqrt(static_cast<double>(points.size()));
  const double wt = options.translation_weight, wr = options.rotation_weight;

  // The prior along a nearly free direction of translation (set below from the start's information).
  double free_weight = 0.0;
  Eigen::Vector2d free_direction = Eigen::Vector2d::Zero();
  auto evaluate = [&](const Rigid2& pose, Eigen::Matrix3d* H, Eigen::Vector3d* g) {
    const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
    double cost = 0.0;
    if (H) {
      H->setZero();
      g->setZero();
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double px = points[i].x(), py = points[i].y();
      double wx = c * px - sn * py + pose.x, wy = sn * px + c * py + pose.y;
      const bool projected = normals && normal[i].x() * normal[i].x() + normal[i].y() * normal[i].y() > 0.5;
      if (projected) {
        // Only the motion along the normal: anchor + n n^T (w - anchor).
        const double along = normal[i].x() * (wx - anchor[i].x()) + normal[i].y() * (wy - anchor[i].y());
        wx = anchor[i].x() + along * normal[i].x();
        wy = anchor[i].y() + along * normal[i].y();
      }
      double gx = 0.0, gy = 0.0;
      const double prob =
          interpolate_probability(grid, wx, wy, H ? &gx : nullptr, H ? &gy : nullptr, options.unknown_probability);
      const double si = point_scale.empty() ? s : s * point_scale[i];
      const double r = si * (1.0 - prob);
      cost += r * r;
      if (H && projected) {
        const double gn = gx * normal[i].x() + gy * normal[i].y();
        gx = gn * normal[i].x();
        gy = gn * normal[i].y();
      }
      if (H) {
        // d(wx, wy)/dtheta = (-sn px - c py, c px - sn py)
        const Eigen::Vector3d J(-si * gx, -si * gy, -si * (gx * (-sn * px - c * py) + gy * (c * px - sn * py)));
        *H += J * J.transpose();
        *g += J * r;
      }
    }
    const Eigen::Vector3d prior_r(wt * (pose.x - prior.x), wt * (pose.y - prior.y),
                                  wr * normalize_angle(pose.theta - prior.theta));
    cost += prior_r.squaredNorm();
    const double free_r = free_weight * free_direction.dot(Eigen::Vector2d(pose.x - prior.x, pose.y - prior.y));
    cost += free_r * free_r;
    if (H) {
      const Eigen::Vector2d jf = free_weight * free_direction;
      H->topLeftCorner<2, 2>() += jf * jf.transpose();
      g->head<2>() += jf * free_r;
      (*H)(0, 0) += wt * wt;
      (*H)(1, 1) += wt * wt;
      (*H)(2, 2) += wr * wr;
      (*g)(0) += wt * prior_r(0);
      (*g)(1) += wt * prior_r(1);
      (*g)(2) += wr * prior_r(2);
    }
    return cost;
  };

  // The points' information on the translation: H's translation block without the prior's terms.
  const auto points_information = [&](const Eigen::Matrix3d& hessian) {
    const Eigen::Vector2d jf = free_weight * free_direction;
    return Eigen::Matrix2d(hessian.topLeftCorner<2, 2>() - wt * wt * Eigen::Matrix2d::Identity() - jf * jf.transpose());
  };
  Eigen::Matrix3d H;
  Eigen::Vector3d g;
  double lambda = 1e-3;
  double cost = evaluate(result.pose, &H, &g);
  if (options.free_direction_floor > 0.0) {
    // Where one direction has less than `floor` of the other's information, the prior makes up the
    // difference along it.
    const Eigen::Matrix2d info = points_information(H);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(info);
    const double smaller = std::max(eig.eigenvalues()(0), 0.0), larger = eig.eigenvalues()(1);
    const double wanted = options.free_direction_floor * larger;
    if (larger > 0.0 && smaller < wanted) {
      free_weight = std::sqrt(wanted - smaller);
      free_direction = eig.eigenvectors().col(0);
      cost = evaluate(result.pose, &H, &g);
    }
  }
  for (int it = 0; it < options.max_iterations; ++it) {
    Eigen::Matrix3d A = H;
    A.diagonal() *= (1.0 + lambda);
    const Eigen::Vector3d delta = A.ldlt().solve(-g);
    const Rigid2 candidate{result.pose.x + delta(0), result.pose.y + delta(1),
                           normalize_angle(result.pose.theta + delta(2))};
    const double new_cost = evaluate(candidate, nullptr, nullptr);
    if (new_cost < cost) {
      result.pose = candidate;
      cost = evaluate(result.pose, &H, &g);
      lambda = std::max(lambda * 0.3, 1e-7);
      if (delta.head<2>().norm() < 1e-5 && std::abs(delta(2)) < 1e-6) break;
    } else {
      lambda *= 10.0;
      if (lambda > 1e6) break;
    }
  }
  {
    // H was last evaluated at result.pose (the start or the last accepted step).
    const Eigen::Matrix2d info = points_information(H);
    result.information_xx = info(0, 0);
    result.information_xy = 0.5 * (info(0, 1) + info(1, 0));
    result.information_yy = info(1, 1);
  }
  double sum = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector2d w = result.pose * p.cast<double>();
    sum += static_cast<double>(interpolate_probability(grid, w.x(), w.y(), nullptr, nullptr, options.unknown_probability));
  }
  result.score = sum / static_cast<double>(points.size());
  result.ok = true;
  return result;
}

}  // namespace flydar::slam
