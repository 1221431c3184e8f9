#include "flydar/rate_estimator/timing_calibrator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "angle.hpp"
#include "fast_math.hpp"

namespace flydar::rate {

TimingCalibrator::TimingCalibrator(const TimingCalibratorConfig& config) : config_(config) { start_run(); }

void TimingCalibrator::reset() { *this = TimingCalibrator(config_); }

double TimingCalibrator::offset_s(double prior_var) const {
  return total_info_ > 0 ? total_weighted_ / (1.0 / prior_var + total_info_) : 0.0;
}

double TimingCalibrator::variance_s2(double prior_var) const {
  return total_info_ > 0 ? 1.0 / (1.0 / prior_var + total_info_) : prior_var;
}

void TimingCalibrator::start_run() {
  run_.clear();
  run_head_ = 0;
  run_count_ = 0;
  run_w_ = run_w2_ = 0;
  next_evaluation_ = static_cast<std::size_t>(std::max(config_.evaluate_every, 1));
}

void TimingCalibrator::on_gyro(double /*t*/, double dt, double w, bool trusted, const UnitOf& unit_of) {
  if (!trusted) {
    if (in_run_) end_run(unit_of);
    return;
  }
  if (!in_run_) {
    in_run_ = true;
    heading_ = 0;
    start_run();
  } else {
    heading_ = wrap_pi_fast(heading_ + w * dt);  // w: the mean rate over the interval (PX4 integrates
                                                 // the gyro); only its value modulo a turn matters
  }
  g_ = w;
}

void TimingCalibrator::on_mag(double t, double age, double mx, double my, double w, double model_range,
                              double model_shift, const UnitOf& unit_of) {
  if (!in_run_) return;
  if (run_.empty()) {
    run_range_ = model_range;
    run_shift_ = 0;
  }
  run_shift_ += model_shift;
  total_shift_ += model_shift;
  if (model_range < 0.8 * run_range_ || std::abs(run_shift_) > config_.max_model_shift_s) {
    start_run();  // the sample-instant model changed under this run: start it again
    run_range_ = model_range;
    run_shift_ = 0;
  }
  // Gyro heading at the sample's model instant (the rate over this interval is g_).
  const Sample s{t, age, mx, my, w, heading_ - g_ * age, total_shift_};
  if (run_.size() < static_cast<std::size_t>(config_.max_run_samples)) {
    run_.push_back(s);
  } else {
    run_[run_head_] = s;
    run_head_ = (run_head_ + 1) % run_.size();
  }
  run_w_ += w;
  run_w2_ += w * w;
  const double nw = static_cast<double>(run_count_ + 1);
  const double spread2 = run_w2_ / nw - (run_w_ / nw) * (run_w_ / nw);
  if (run_.size() > 1 && t - run_[run_head_].t >= config_.max_run_s &&
      spread2 > config_.min_rate_spread * config_.min_rate_spread) {
    // Long enough, and the rate changed enough in it to count: closed here and a new run begins
    // (the gyro heading carries on).
    end_run(unit_of);
    in_run_ = true;
    return;
  }
  if (++run_count_ >= next_evaluation_) {
    combine(unit_of);
    const auto full = static_cast<std::size_t>(config_.max_run_samples);
    next_evaluation_ = std::min(2 * next_evaluation_, next_evaluation_ + full);
  }
}

namespace {
// The least-squares fit of one run, with NH harmonics and (MF) the motor's field: the size of the
// normal equations, np = 3 + 2 NH (+ 2), fixed at compile time, and their sums accumulated 16
// samples at a time as dot products of the regressors' rows (vector operations rather than one
// outer product per sample). at(i) gives the run's samples in time order.
template <int NH, bool MF, class At>
bool fit_run(std::size_t n, const At& at, const TimingCalibrator::UnitOf& unit_of, double min_rate_spread,
             double& eps, double& var) {
  constexpr int NP = 3 + 2 * NH + (MF ? 2 : 0);
  constexpr int kBatch = 16;  // samples per rank-kBatch update of the normal equations
  using Matrix = Eigen::Matrix<double, NP, NP>;
  using Vector = Eigen::Matrix<double, NP, 1>;
  Matrix am = Matrix::Zero();
  Vector bv = Vector::Zero();
  Eigen::Matrix<double, NP, kBatch, Eigen::RowMajor> xb;  // regressors of the batch, one column each
  Eigen::Matrix<double, kBatch, 1> yb;
  int nb = 0;
  auto flush = [&] {
    if (nb == 0) return;
    xb.rightCols(kBatch - nb).setZero();
    yb.tail(kBatch - nb).setZero();
    for (int r = 0; r < NP; ++r) {  // lower triangle: dot products of the regressors' rows
      for (int c = 0; c <= r; ++c) am(r, c) += xb.row(r).dot(xb.row(c));
      bv(r) += xb.row(r).dot(yb.transpose());
    }
    nb = 0;
  };
  const double t0 = at(0).t;
  const double ref_shift = at(n - 1).shift;
  double yy = 0, sum_w = 0, sum_w2 = 0;
  double last = 0;
  bool have = false;
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& s = at(i);
    double ux = 0, uy = 0;
    if (!unit_of(s.mx, s.my, ux, uy)) continue;
    const double phase = atan2_fast(-uy, ux);
    // Against the model of the run's last sample: where the model moved the instants d later since
    // this sample was taken, its instant is d later too, where the gyro heading was w d further on
    // (the same re-referencing as the closed runs' shift_at in combine()).
    double y = wrap_pi_fast(phase - s.gyro_heading - s.w * (ref_shift - s.shift));
    if (have) y = last + wrap_pi_fast(y - last);  // unwrapped through the run
    last = y;
    have = true;
    // Regressors: 1, t, w; cos k phi, sin k phi for k = 1..nh (from the unit vector by the
    // angle-addition recurrence); w^2 cos phi, w^2 sin phi.
    const double radius = std::sqrt(ux * ux + uy * uy);
    const double c1 = radius > 0 ? ux / radius : 1.0, s1 = radius > 0 ? -uy / radius : 0.0;
    auto x = xb.col(nb);
    x(0) = 1.0;
    x(1) = s.t - t0;
    x(2) = s.w;
    double ck = c1, sk = s1;
    for (int k = 1; k <= NH; ++k) {
      x(1 + 2 * k) = ck;
      x(2 + 2 * k) = sk;
      const double next = ck * c1 - sk * s1;
      sk = sk * c1 + ck * s1;
      ck = next;
    }
    if constexpr (MF) {
      x(3 + 2 * NH) = s.w * s.w * c1;
      x(4 + 2 * NH) = s.w * s.w * s1;
    }
    yb(nb) = y;
    if (++nb == kBatch) flush();
    yy += y * y;
    sum_w += s.w;
    sum_w2 += s.w * s.w;
    ++used;
  }
  flush();
  if (used < 10) return false;
  const double nu = static_cast<double>(used);
  const double mean_w = sum_w / nu;
  const double var_w = sum_w2 / nu - mean_w * mean_w;
  if (!(var_w > min_rate_spread * min_rate_spread)) return false;
  am.template triangularView<Eigen::StrictlyUpper>() = am.transpose();
  Eigen::LDLT<Matrix> ldlt(am);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  const Vector p = ldlt.solve(bv);
  const double rss = std::max(yy - p.dot(bv), 0.0);
  const double sigma2 = rss / std::max(nu - NP, 1.0);
  const Vector e2 = Vector::Unit(2);
  eps = -p(2);
  var = ldlt.solve(e2)(2) * sigma2;
  return std::isfinite(eps) && var > 0;
}

// fit_run for a number of harmonics known at run time (0..4).
template <bool MF, class At>
bool fit_run_with(int nh, std::size_t n, const At& at, const TimingCalibrator::UnitOf& unit_of,
                  double min_rate_spread, double& eps, double& var) {
  switch (nh) {
    case 0: return fit_run<0, MF>(n, at, unit_of, min_rate_spread, eps, var);
    case 1: return fit_run<1, MF>(n, at, unit_of, min_rate_spread, eps, var);
    case 2: return fit_run<2, MF>(n, at, unit_of, min_rate_spread, eps, var);
    case 3: return fit_run<3, MF>(n, at, unit_of, min_rate_spread, eps, var);
    default: return fit_run<4, MF>(n, at, unit_of, min_rate_spread, eps, var);
  }
}
}  // namespace

bool TimingCalibrator::run_estimate(const std::vector<Sample>& run, std::size_t head, const UnitOf& unit_of,
                                    double& eps, double& var) const {
  const std::size_t n = run.size();
  if (n < 10) return false;
  // In time order (the ring may have wrapped).
  auto at = [&](std::size_t i) -> const Sample& { return run[(head + i) % n]; };
  if (at(n - 1).t - at(0).t < config_.min_run_s) return false;
  // Regressors: 1, t, w and, for the iron calibration's residual errors (hard iron: first harmonic
  // of the heading, soft iron: second), cos k phi, sin k phi for k = 1..harmonics, and the motor's
  // field (below).
  const int nh = std::clamp(config_.harmonics, 0, 4);
  const double spread = config_.min_rate_spread;
  return config_.motor_field ? fit_run_with<true>(nh, n, at, unit_of, spread, eps, var)
                             : fit_run_with<false>(nh, n, at, unit_of, spread, eps, var);
}

void TimingCalibrator::refresh(const UnitOf& unit_of) {
  info_ = retired_info_;
  weighted_ = retired_weighted_;
  for (Run& r : closed_) {
    double eps = 0, var = 0;
    if (run_estimate(r.samples, 0, unit_of, eps, var) && var < r.var) {
      r.eps = eps;
      r.var = var;
    }
    info_ += 1.0 / r.var;
    weighted_ += (r.eps - r.shift_at) / r.var;
  }
  combine(unit_of);
}

void TimingCalibrator::combine(const UnitOf& unit_of) {
  double eps = 0, var = 0;
  // Closed runs measured the offset against the sample-instant model of their time; the model has
  // moved its instants by total_shift_ - shift_at since (an instant later by s is an age shorter
  // by s: the offset to add grows by s).
  double info = info_, weighted = weighted_ + total_shift_ * info_;
  if (in_run_ && run_estimate(run_, run_head_, unit_of, eps, var)) {
    info += 1.0 / var;
    weighted += eps / var;
  }
  if (info > 0) {
    offset_ = weighted / info;
    total_info_ = info;
    total_weighted_ = weighted;
  }
}

void TimingCalibrator::end_run(const UnitOf& unit_of) {
  in_run_ = false;
  double eps = 0, var = 0;
  if (run_estimate(run_, run_head_, unit_of, eps, var)) {
    info_ += 1.0 / var;
    weighted_ += (eps - total_shift_) / var;
    ++runs_used_;
    // Kept (in time order) for re-evaluation with a better iron calibration later.
    Run r;
    r.eps = eps;
    r.var = var;
    r.shift_at = total_shift_;
    r.samples.reserve(run_.size());
    for (std::size_t i = 0; i < run_.size(); ++i) r.samples.push_back(run_[(run_head_ + i) % run_.size()]);
    closed_.push_back(std::move(r));
    if (static_cast<int>(closed_.size()) > config_.max_kept_runs) {
      retired_info_ += 1.0 / closed_.front().var;  // no longer re-evaluated, still counted
      retired_weighted_ += (closed_.front().eps - closed_.front().shift_at) / closed_.front().var;
      closed_.erase(closed_.begin());
    }
  }
  start_run();
  combine(unit_of);
}

}  // namespace flydar::rate
