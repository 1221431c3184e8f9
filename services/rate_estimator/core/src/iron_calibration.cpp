#include "flydar/rate_estimator/iron_calibration.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "angle.hpp"

namespace flydar::rate {

IronCalibration::IronCalibration(const IronCalibrationConfig& config)
    : config_(config), lambda_(std::exp(-1.0 / std::max(config.memory_samples, 1.0))) {
  config_.coverage_bins = std::clamp(config_.coverage_bins, 4, 64);
  for (int b = 0; b < config_.coverage_bins; ++b) {
    const double a = kTwoPi * b / config_.coverage_bins;
    edge_x_[static_cast<std::size_t>(b)] = std::cos(a);
    edge_y_[static_cast<std::size_t>(b)] = std::sin(a);
  }
}

namespace {
// The half-turn of a direction: 0 for angles in [0, pi), 1 for [pi, 2 pi).
inline int half_of(double x, double y) { return (y < 0 || (y == 0 && x < 0)) ? 1 : 0; }
}  // namespace

std::size_t IronCalibration::bin_of(double dx, double dy) const {
  // The bin of angle atan2(dy, dx) in [0, 2 pi), found by bisection over the bins' first edges
  // compared without trigonometry: first by half-turn, within one by the sign of the cross product.
  if (dx == 0 && dy == 0) return 0;
  const int h = half_of(dx, dy);
  std::size_t lo = 0, hi = static_cast<std::size_t>(config_.coverage_bins);  // edge lo <= angle < edge hi
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    const double ex = edge_x_[mid], ey = edge_y_[mid];
    const int he = half_of(ex, ey);
    const bool at_or_after = he != h ? he < h : ex * dy - ey * dx >= 0;
    (at_or_after ? lo : hi) = mid;
  }
  return lo;
}

void IronCalibration::reset() { *this = IronCalibration(config_); }

void IronCalibration::add(double mx, double my) {
  ++samples_;
  if (!valid_) {
    buf_x_[buf_head_] = mx;
    buf_y_[buf_head_] = my;
    buf_head_ = (buf_head_ + 1) % kBuffer;
    buf_n_ = std::min(buf_n_ + 1, kBuffer);
    if (buf_n_ >= static_cast<std::size_t>(config_.min_samples) && ++since_fit_ >= config_.refit_every) {
      since_fit_ = 0;
      first_fit();
    }
    return;
  }
  accumulate(mx, my);
  update_coverage(mx, my);
  if (++since_fit_ >= config_.refit_every) {
    since_fit_ = 0;
    solve();
  }
}

void IronCalibration::accumulate(double mx, double my) {
  const double x = (mx - ref_x_) / scale_, y = (my - ref_y_) / scale_;
  const double v[5] = {x * x, x * y, y * y, x, y};
  // The new terms in the order of sums_, then every sum decays and takes its term (fixed-size
  // vectors: a few vector instructions).
  using Sums = Eigen::Matrix<double, kSums, 1>;
  Sums term;
  term << v[0] * v[0], v[0] * v[1], v[0] * v[2], v[0] * v[3], v[0] * v[4],  //
      v[1] * v[1], v[1] * v[2], v[1] * v[3], v[1] * v[4],                   //
      v[2] * v[2], v[2] * v[3], v[2] * v[4],                                //
      v[3] * v[3], v[3] * v[4],                                             //
      v[4] * v[4],                                                          //
      v[0], v[1], v[2], v[3], v[4];
  Eigen::Map<Sums> sums(sums_);
  sums = lambda_ * sums + term;
}

std::size_t IronCalibration::covered_bins(double cx, double cy) const {
  std::array<bool, 64> seen{};
  for (std::size_t i = 0; i < buf_n_; ++i) {
    seen[bin_of(buf_x_[i] - cx, buf_y_[i] - cy)] = true;
  }
  return static_cast<std::size_t>(std::count(seen.begin(), seen.begin() + config_.coverage_bins, true));
}

bool IronCalibration::first_fit() {
  // The buffer, centred on its mean and scaled by its spread (not spinning: no spread, no fit).
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < buf_n_; ++i) {
    sx += buf_x_[i];
    sy += buf_y_[i];
  }
  const double n = static_cast<double>(buf_n_);
  ref_x_ = sx / n;
  ref_y_ = sy / n;
  double ss = 0;
  for (std::size_t i = 0; i < buf_n_; ++i) ss += std::pow(buf_x_[i] - ref_x_, 2) + std::pow(buf_y_[i] - ref_y_, 2);
  scale_ = std::sqrt(ss / n);
  if (scale_ < 0.01) return false;  // gauss: the samples do not trace a circle
  for (auto& v : sums_) v = 0;
  const double keep = lambda_;
  lambda_ = 1.0;
  for (std::size_t i = 0; i < buf_n_; ++i) accumulate(buf_x_[i], buf_y_[i]);
  lambda_ = keep;
  if (!solve_conic()) return false;
  if (covered_bins(cx_, cy_) < static_cast<std::size_t>(std::ceil(config_.min_coverage * config_.coverage_bins))) {
    valid_ = false;
    return false;
  }
  // A body at rest gives a blob of noise that "covers" every angle around its own centre: the
  // Earth's horizontal field is a circle of 0.1-0.5 G traced cleanly.
  double scatter = 0;
  for (std::size_t i = 0; i < buf_n_; ++i) {
    double ux = 0, uy = 0;
    apply(buf_x_[i], buf_y_[i], ux, uy);
    scatter += std::pow(std::hypot(ux, uy) - 1.0, 2);
  }
  scatter = std::sqrt(scatter / static_cast<double>(buf_n_));
  if (radius_ < config_.min_radius_g || scatter > config_.max_scatter) {
    valid_ = false;
    return false;
  }
  // Re-centre the accumulation on the fitted centre, at the fitted size.
  ref_x_ = cx_;
  ref_y_ = cy_;
  scale_ = radius_;
  for (auto& v : sums_) v = 0;
  lambda_ = 1.0;
  for (std::size_t i = 0; i < buf_n_; ++i) {
    accumulate(buf_x_[i], buf_y_[i]);
    update_coverage(buf_x_[i], buf_y_[i]);
  }
  lambda_ = keep;
  valid_ = true;
  return true;
}

void IronCalibration::update_coverage(double mx, double my) {
  // Around the current centre (or the reference before the first fit).
  const double ox = valid_ ? cx_ : ref_x_, oy = valid_ ? cy_ : ref_y_;
  bin_seen_[bin_of(mx - ox, my - oy)] = samples_;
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
  return solve_conic();
}

bool IronCalibration::solve_conic() {
  Eigen::Matrix<double, 5, 5> m;
  Eigen::Matrix<double, 5, 1> r;
  int n = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = i; j < 5; ++j, ++n) m(i, j) = m(j, i) = sums_[n];
  for (int i = 0; i < 5; ++i) r(i) = sums_[n++];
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
  ++fits_;
  return true;
}

void IronCalibration::apply(double mx, double my, double& ux, double& uy) const {
  const double dx = mx - cx_, dy = my - cy_;
  ux = w_[0][0] * dx + w_[0][1] * dy;
  uy = w_[1][0] * dx + w_[1][1] * dy;
}

}  // namespace flydar::rate
