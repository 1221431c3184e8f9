#include "flydar/rate_estimator/timing_calibrator.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "flydar/common/frames.hpp"

namespace flydar::rate {

TimingCalibrator::TimingCalibrator(const TimingCalibratorConfig& config) : config_(config) {}

void TimingCalibrator::reset() { *this = TimingCalibrator(config_); }

double TimingCalibrator::variance_s2(double prior_var) const {
  return total_info_ > 0 ? 1.0 / (1.0 / prior_var + total_info_) : prior_var;
}

void TimingCalibrator::on_gyro(double t, double dt, double w, bool trusted) {
  if (!trusted) {
    if (in_run_) end_run();
    return;
  }
  if (!in_run_) {
    in_run_ = true;
    run_start_ = t0_ = t;
    heading_ = 0;
    have_y_ = false;
    for (auto& r : a_)
      for (auto& v : r) v = 0;
    b_[0] = b_[1] = b_[2] = 0;
    yy_ = 0;
    n_ = 0;
  } else {
    heading_ += w * dt;  // w: the mean rate over the interval (PX4 integrates the gyro)
  }
  g_ = w;
}

void TimingCalibrator::on_mag(double t, double age, double phase, double w, double model_range) {
  if (!in_run_) return;
  if (n_ == 0) run_range_ = model_range;
  if (model_range < 0.8 * run_range_) {
    // The sample-instant model changed under this run: start it again.
    n_ = 0;
    have_y_ = false;
    t0_ = t;
    heading_ = 0;
    for (auto& r : a_)
      for (auto& v : r) v = 0;
    b_[0] = b_[1] = b_[2] = 0;
    yy_ = 0;
    run_range_ = model_range;
  }
  // Gyro heading at the sample's model instant (the rate over this interval is g_).
  const double gyro_heading = heading_ - g_ * age;
  double y = wrap_pi(phase - gyro_heading);
  if (have_y_) y = last_y_ + wrap_pi(y - last_y_);  // unwrapped within the run
  last_y_ = y;
  have_y_ = true;
  const double x[3] = {1.0, t - t0_, w};
  for (int i = 0; i < 3; ++i) {
    b_[i] += x[i] * y;
    for (int j = 0; j < 3; ++j) a_[i][j] += x[i] * x[j];
  }
  yy_ += y * y;
  t_last_ = t;
  if (++n_ % 100 == 0) combine();
}

void TimingCalibrator::combine() {
  double eps = 0, var = 0;
  double info = info_, weighted = weighted_;
  if (run_estimate(eps, var)) {
    info += 1.0 / var;
    weighted += eps / var;
  }
  if (info > 0) {
    offset_ = weighted / info;
    total_info_ = info;
  }
}

bool TimingCalibrator::run_estimate(double& eps, double& var) const {
  if (n_ < 10 || t_last_ - t0_ < config_.min_run_s) return false;
  const double mean_w = a_[0][2] / n_;
  const double var_w = a_[2][2] / n_ - mean_w * mean_w;
  if (!(var_w > config_.min_rate_spread * config_.min_rate_spread)) return false;
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  for (int i = 0; i < 3; ++i) {
    b(i) = b_[i];
    for (int j = 0; j < 3; ++j) a(i, j) = a_[i][j];
  }
  Eigen::LDLT<Eigen::Matrix3d> ldlt(a);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::Vector3d p = ldlt.solve(b);
  const double rss = std::max(yy_ - p.dot(b), 0.0);
  const double sigma2 = rss / std::max(n_ - 3, 1);
  const Eigen::Matrix3d cov = ldlt.solve(Eigen::Matrix3d::Identity()) * sigma2;
  eps = -p(2);
  var = cov(2, 2);
  return std::isfinite(eps) && var > 0;
}

void TimingCalibrator::end_run() {
  in_run_ = false;
  double eps = 0, var = 0;
  if (run_estimate(eps, var)) {
    info_ += 1.0 / var;
    weighted_ += eps / var;
    ++runs_used_;
  }
  n_ = 0;
  combine();
}

}  // namespace flydar::rate
