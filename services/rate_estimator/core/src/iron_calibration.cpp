#include "flydar/rate_estimator/iron_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "flydar/common/frames.hpp"

namespace flydar::rate {

IronCalibration::IronCalibration(const IronCalibrationConfig& config)
    : config_(config), lambda_(std::exp(-1.0 / std::max(config.memory_samples, 1.0))) {
  config_.coverage_bins = std::clamp(config_.coverage_bins, 4, 64);
}

void IronCalibration::reset() { *this = IronCalibration(config_); }

void IronCalibration::add(double mx, double my) {
  ++samples_;
  if (!have_ref_) {
    batch_x_[static_cast<std::size_t>(batch_n_)] = mx;
    batch_y_[static_cast<std::size_t>(batch_n_)] = my;
    if (++batch_n_ < std::min(config_.min_samples, 64)) return;
    // Reference: the batch's mean (inside the ellipse) and spread.
    double sx = 0, sy = 0;
    for (int i = 0; i < batch_n_; ++i) {
      sx += batch_x_[static_cast<std::size_t>(i)];
      sy += batch_y_[static_cast<std::size_t>(i)];
    }
    ref_x_ = sx / batch_n_;
    ref_y_ = sy / batch_n_;
    double ss = 0;
    for (int i = 0; i < batch_n_; ++i) {
      ss += std::pow(batch_x_[static_cast<std::size_t>(i)] - ref_x_, 2) +
            std::pow(batch_y_[static_cast<std::size_t>(i)] - ref_y_, 2);
    }
    scale_ = std::max(std::sqrt(ss / batch_n_), 1e-6);
    have_ref_ = true;
    const int n = batch_n_;
    batch_n_ = 0;
    for (int i = 0; i < n; ++i) add(batch_x_[static_cast<std::size_t>(i)], batch_y_[static_cast<std::size_t>(i)]);
    samples_ -= static_cast<std::uint64_t>(n);
    return;
  }
  const double x = (mx - ref_x_) / scale_, y = (my - ref_y_) / scale_;
  const double v[5] = {x * x, x * y, y * y, x, y};
  for (int i = 0; i < 5; ++i) {
    r_[i] = lambda_ * r_[i] + v[i];
    for (int j = i; j < 5; ++j) m_[i][j] = lambda_ * m_[i][j] + v[i] * v[j];
  }
  update_coverage(mx, my);
  if (++since_fit_ >= config_.refit_every) {
    since_fit_ = 0;
    solve();
  }
}

void IronCalibration::update_coverage(double mx, double my) {
  // Around the current centre (or the reference before the first fit).
  const double ox = valid_ ? cx_ : ref_x_, oy = valid_ ? cy_ : ref_y_;
  const double a = wrap_2pi(std::atan2(my - oy, mx - ox));
  const auto bin = std::min(static_cast<int>(a / kTwoPi * config_.coverage_bins), config_.coverage_bins - 1);
  bin_seen_[static_cast<std::size_t>(bin)] = samples_;
}

bool IronCalibration::solve() {
  // Covered: bins that saw a sample within the memory.
  const auto recent = static_cast<std::uint64_t>(config_.memory_samples);
  int covered = 0;
  for (int b = 0; b < config_.coverage_bins; ++b) {
    const std::uint64_t s = bin_seen_[static_cast<std::size_t>(b)];
    if (s != 0 && samples_ - s <= recent) ++covered;
  }
  if (covered < config_.min_coverage * config_.coverage_bins) return false;

  Eigen::Matrix<double, 5, 5> m;
  Eigen::Matrix<double, 5, 1> r;
  for (int i = 0; i < 5; ++i) {
    r(i) = r_[i];
    for (int j = i; j < 5; ++j) m(i, j) = m(j, i) = m_[i][j];
  }
  const Eigen::Matrix<double, 5, 1> p = m.ldlt().solve(r);
  if (!p.allFinite()) return false;
  const double a = p(0), b = p(1) / 2, c = p(2), d = p(3), e = p(4);
  const double det = a * c - b * b;
  if (!(det > 0) || !(a > 0)) return false;  // not an ellipse
  // Centre: grad = 0  ->  [a b; b c] x0 = -[d; e] / 2.
  const double x0 = -(c * d - b * e) / (2 * det);
  const double y0 = -(a * e - b * d) / (2 * det);
  // (X - x0)' A (X - x0) = 1 + x0' A x0 =: k
  const double k = 1 + a * x0 * x0 + 2 * b * x0 * y0 + c * y0 * y0;
  if (!(k > 0)) return false;
  // Shape in gauss: S = A / (k scale^2); W = sqrt(S) (symmetric, by eigen decomposition).
  Eigen::Matrix2d s;
  s << a, b, b, c;
  s /= k * scale_ * scale_;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(s);
  const Eigen::Vector2d ev = eig.eigenvalues();
  if (!(ev.minCoeff() > 0)) return false;
  const Eigen::Matrix2d w = eig.eigenvectors() * ev.cwiseSqrt().asDiagonal() * eig.eigenvectors().transpose();
  cx_ = ref_x_ + x0 * scale_;
  cy_ = ref_y_ + y0 * scale_;
  w_[0][0] = w(0, 0);
  w_[0][1] = w(0, 1);
  w_[1][0] = w(1, 0);
  w_[1][1] = w(1, 1);
  radius_ = 1.0 / std::sqrt(std::sqrt(ev(0) * ev(1)));  // geometric mean of the semi-axes
  valid_ = true;
  ++fits_;
  return true;
}

void IronCalibration::apply(double mx, double my, double& ux, double& uy) const {
  const double dx = mx - cx_, dy = my - cy_;
  ux = w_[0][0] * dx + w_[0][1] * dy;
  uy = w_[1][0] * dx + w_[1][1] * dy;
}

}  // namespace flydar::rate
