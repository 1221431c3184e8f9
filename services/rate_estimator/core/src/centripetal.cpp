#include "flydar/rate_estimator/centripetal.hpp"

#include <algorithm>
#include <cmath>

namespace flydar::rate {

CentripetalModel::CentripetalModel(const CentripetalConfig& config)
    : config_(config), lambda_(std::exp(-1.0 / std::max(config.memory_samples, 1.0))) {}

void CentripetalModel::reset() { *this = CentripetalModel(config_); }

void CentripetalModel::learn(double w, double ax, double ay) {
  const double x = w * w;
  n_ = lambda_ * n_ + 1;
  sx_ = lambda_ * sx_ + x;
  sxx_ = lambda_ * sxx_ + x * x;
  sy_[0] = lambda_ * sy_[0] + ax;
  sy_[1] = lambda_ * sy_[1] + ay;
  sxy_[0] = lambda_ * sxy_[0] + x * ax;
  sxy_[1] = lambda_ * sxy_[1] + x * ay;
  if (++count_ % 16 == 0) solve();
}

void CentripetalModel::solve() {
  if (count_ < static_cast<std::uint64_t>(config_.min_samples)) return;
  const double mx = sx_ / n_;
  const double var = sxx_ / n_ - mx * mx;
  if (!(var > config_.min_spread_rad2_s2 * config_.min_spread_rad2_s2)) return;
  double slope[2], icept[2];
  for (int k = 0; k < 2; ++k) {
    const double my = sy_[k] / n_;
    slope[k] = (sxy_[k] / n_ - mx * my) / var;
    icept[k] = my - slope[k] * mx;
  }
  const double rx = -slope[0], ry = -slope[1];
  const double r = std::hypot(rx, ry);
  if (!(r >= config_.min_radius_m)) return;
  rx_ = rx;
  ry_ = ry;
  bx_ = icept[0];
  by_ = icept[1];
  radius_ = r;
  valid_ = true;
}

double CentripetalModel::project(double ax, double ay) const {
  return ((bx_ - ax) * rx_ + (by_ - ay) * ry_) / radius_;
}

}  // namespace flydar::rate
