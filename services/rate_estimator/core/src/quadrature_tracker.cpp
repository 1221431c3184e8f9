#include "flydar/rate_estimator/quadrature_tracker.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "angle.hpp"
#include "fast_math.hpp"

namespace flydar::rate {
namespace {
enum : int { kPsi = 0, kW = 1, kC = 2, kB = 3, kD = 4, kE = 5, kGc = 6, kGs = 7 };

// f(std::integral_constant<int, i>) for i = 0..N-1, unrolled at compile time.
template <int N, class F>
inline void for_each_index(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) { (f(std::integral_constant<int, I>{}), ...); }
  (std::make_integer_sequence<int, N>{});
}
}

QuadratureTracker::QuadratureTracker(const QuadratureTrackerConfig& config)
    : config_(config),
      iron_(config.iron),
      timing_(config.timing),
      centripetal_(config.centripetal),
      calib_(config.timing_calibration) {
  reset();
}

const TimingCalibrator::UnitOf& QuadratureTracker::unit_of() {
  // The timing calibrator re-computes phases of stored readings with the current iron fit. Built
  // again only when the fit changed (two calls per sample; the calibrator rarely reads it).
  if (unit_fits_ != iron_.fits() || unit_.valid != iron_.valid()) {
    unit_fits_ = iron_.fits();
    unit_.valid = iron_.valid();
    unit_.cx = iron_.centre_x();
    unit_.cy = iron_.centre_y();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) unit_.w[i][j] = iron_.matrix(i, j);
  }
  return unit_;
}

void QuadratureTracker::reset() {
  iron_.reset();
  unit_ = {};
  unit_fits_ = ~std::uint64_t{0};
  timing_.reset();
  centripetal_.reset();
  calib_.reset();
  next_refresh_fits_ = kFirstRefreshFits;
  applied_offset_ = 0;
  north_.reset();
  have_t0_ = false;
  t_ = 0;
  last_mag_t_ = last_imu_t_ = -1e9;
  saturated_ = false;
  running_ = false;
  state_ = State::Initialising;
  for (auto& v : x_) v = 0;
  for (auto& row : p_)
    for (auto& v : row) v = 0;
  radial_var_ = 0.05 * 0.05;
  accel_var_ = 1.0;
  have_bias_ = false;
  timing_generation_ = timing_.generation();
  acq_.clear();
}

double QuadratureTracker::phase_noise_rad() const {
  return std::sqrt(std::max(radial_var_, config_.phase_noise_floor_rad * config_.phase_noise_floor_rad));
}

double QuadratureTracker::accel_noise_m_s2() const {
  return std::sqrt(std::max(accel_var_, config_.accel_noise_m_s2 * config_.accel_noise_m_s2));
}

const QuadratureTracker::Response& QuadratureTracker::response(Response& cache, double dt) const {
  if (dt != cache.dt) {
    // First-order rate response towards the target c:  w(t+dt) = c + (w - c) beta.
    const double tau = config_.rate_time_constant_s;
    const double beta = std::exp(-dt / tau);
    cache.dt = dt;
    cache.f01 = tau * (1.0 - beta);
    cache.f02 = dt - cache.f01;
    cache.f11 = beta;
    cache.f12 = 1.0 - beta;
  }
  return cache;
}

void QuadratureTracker::predict(double dt) {
  if (dt <= 0) return;
  const Response& f = response(predict_response_, dt);
  const double f01 = f.f01, f02 = f.f02, f11 = f.f11, f12 = f.f12;
  x_[kPsi] = wrap_2pi_fast(x_[kPsi] + f01 * x_[kW] + f02 * x_[kC]);  // kept in [0, 2 pi)
  x_[kW] = f11 * x_[kW] + f12 * x_[kC];
  // P = F P F' + Q; F is the identity except rows psi and w. Rows 0 and 1 of F P (vectors); of
  // F P F' the 2x2 block of psi and w is computed from them, and columns 0 and 1 of the other rows
  // are those rows' transposes (P is symmetric).
  using Row8 = Eigen::Matrix<double, 1, kN>;
  Eigen::Map<Row8> p0(p_[0]), p1(p_[1]);
  const Eigen::Map<const Row8> p2(p_[2]);
  const Row8 r0 = p0 + f01 * p1 + f02 * p2;
  const Row8 r1 = f11 * p1 + f12 * p2;
  p0 = r0;
  p1 = r1;
  p_[0][0] = r0[0] + f01 * r0[1] + f02 * r0[2];
  p_[0][1] = f11 * r0[1] + f12 * r0[2];
  p_[1][0] = r1[0] + f01 * r1[1] + f02 * r1[2];
  p_[1][1] = f11 * r1[1] + f12 * r1[2];
  for_each_index<kN - 2>([&](auto j) {
    constexpr int i = j() + 2;
    p_[i][0] = r0[i];
    p_[i][1] = r1[i];
  });
  // The target walks (a Wiener process of intensity sigma^2); through the first-order response
  // it reaches w and psi as its first and second integrals / tau (dt << tau). Like the response,
  // the noise is kept for the last dt and intensity.
  const double sigma = t_ < manoeuvre_until_ ? config_.target_walk_manoeuvre : config_.target_walk;
  Noise& q = noise_;
  if (dt != q.dt || sigma != q.sigma) {
    const double qt = sigma * sigma;
    const double dt2 = dt * dt, dt3 = dt2 * dt, it = 1.0 / config_.rate_time_constant_s;
    q.dt = dt;
    q.sigma = sigma;
    q.cc = qt * dt;
    q.wc = qt * dt2 / 2.0 * it;
    q.ww = qt * dt3 / 3.0 * it * it;
    q.pc = qt * dt3 / 6.0 * it;
    q.pw = qt * dt2 * dt2 / 8.0 * it * it;
    q.pp = qt * dt3 * dt2 / 20.0 * it * it;
    q.b = config_.gyro_bias_walk * config_.gyro_bias_walk * dt;
    q.d = config_.timing_walk * config_.timing_walk * dt;
    q.e = config_.centripetal_walk * config_.centripetal_walk * dt;
    q.g = config_.tilt_walk * config_.tilt_walk * dt;
  }
  p_[2][2] += q.cc;
  p_[1][2] += q.wc;
  p_[1][1] += q.ww;
  p_[0][2] += q.pc;
  p_[0][1] += q.pw;
  p_[0][0] += q.pp;
  p_[2][1] = p_[1][2];
  p_[2][0] = p_[0][2];
  p_[1][0] = p_[0][1];
  p_[kB][kB] += q.b;
  p_[kD][kD] += q.d;
  p_[kE][kE] += q.e;
  p_[kGc][kGc] += q.g;
  p_[kGs][kGs] += q.g;
}

template <int N>
double QuadratureTracker::update(double innovation, const Row<N>& h, double r, double* variance) {
  // Row-wise with fixed-size vectors (each row operation unrolled into a few vector
  // instructions; the rank-1 downdate's rows unrolled at compile time too).
  using Row8 = Eigen::Matrix<double, 1, kN>;
  // v = P h'. P is symmetric, so v is the sum of the rows h selects.
  Row8 v = Row8::Zero();
  for (int k = 0; k < N; ++k) v.noalias() += h.value[k] * Eigen::Map<const Row8>(p_[h.index[k]]);
  double s = r;
  for (int k = 0; k < N; ++k) s += h.value[k] * v[h.index[k]];
  if (variance) *variance = s;
  if (!(s > 0) || !std::isfinite(innovation)) {
    count_event("numerical");
    return 1e12;
  }
  const double nis = innovation * innovation / s;
  if (nis > config_.gate_sigma * config_.gate_sigma) return nis;
  // Gain k = v / s; the timing offset d is corrected only while correct_timing_ (estimate_timing,
  // the rate not changing violently); otherwise it is a "consider" parameter: k_d = 0, its
  // uncertainty is in s, its cross-covariances are updated. With P' = P - k v' - v k' + k s k'
  // that is P' = P - v v' / s everywhere except P_dd, which keeps its value.
  const bool consider = !correct_timing_;
  const double d = x_[kD];
  Eigen::Map<Row8>(x_) += v * (innovation / s);
  if (consider) x_[kD] = d;
  const double p_dd = p_[kD][kD];
  // P -= a a': a_i a_j = a_j a_i, P stays exactly symmetric. (One division, not eight: the
  // downdate would wait for them.)
  const Row8 a = v * (1.0 / std::sqrt(s));
  for_each_index<kN>([&](auto i) { Eigen::Map<Row8>(p_[i()]) -= a[i()] * a; });
  if (consider) p_[kD][kD] = p_dd;
  return nis;
}

void QuadratureTracker::note_innovation(double nis, double t) {
  // Clipped, so that one outlier cannot declare a manoeuvre by itself.
  nis_mean_ += 0.1 * (std::min(nis, 9.0) - nis_mean_);
  if (nis_mean_ > config_.manoeuvre_nis) manoeuvre_until_ = t + config_.manoeuvre_hold_s;
}

void QuadratureTracker::lose(const char* why) {
  count_event(why);
  running_ = false;
  state_ = State::Lost;
  acq_.clear();
}

void QuadratureTracker::rebase_phase(double phase, double age, double age_var) {
  // psi = phase + w (age + d): psi and d start correlated, so that later samples at a constant
  // rate cannot move d along the direction they do not see.
  const double w = x_[kW];
  const double noise = phase_noise_rad();
  const double predicted = x_[kPsi] - w * (age + x_[kD]);
  x_[kPsi] += wrap_pi(phase - predicted) - w * x_[kD];  // keeps the turn count of psi
  x_[kD] = 0;
  for (int i = 0; i < kN; ++i) p_[i][kD] = p_[kD][i] = p_[i][kPsi] = p_[kPsi][i] = 0;
  p_[kD][kD] = age_var + config_.mag_latency_sd_s * config_.mag_latency_sd_s;
  p_[kPsi][kPsi] = noise * noise + w * w * p_[kD][kD];
  p_[kPsi][kD] = p_[kD][kPsi] = w * p_[kD][kD];
  timing_generation_ = timing_.generation();
}

double QuadratureTracker::gyro_lag(double interval) const {
  if (!config_.gyro_averaged) return 0.0;
  // The mean of point samples spaced dt, the last at the stamp, is the rate (T - dt) / 2 ago.
  const double dt = config_.gyro_sample_hz > 0 ? std::min(1.0 / config_.gyro_sample_hz, interval) : 0.0;
  return 0.5 * (interval - dt);
}

double QuadratureTracker::gyro_lead() const {
  // Those means times T add up to the heading half a sample period after the stamps (each point
  // sample stands for the period around it).
  return config_.gyro_averaged && config_.gyro_sample_hz > 0 ? 0.5 / config_.gyro_sample_hz : 0.0;
}

bool QuadratureTracker::gyro_usable(const ImuInput& s) {
  const double range = s.gyro_range_rad_s > 0 ? s.gyro_range_rad_s : config_.gyro_range_rad_s;
  const double limit = range * (1.0 - config_.gyro_margin);
  if (s.gyro_clipped || std::abs(s.gyro_z_rad_s) >= limit) return false;
  if (running_ && state_ == State::Tracking) {
    // The tracked rate is beyond the range: a reading inside it cannot be true.
    const double w = x_[kW];
    if (std::abs(w) > limit + 3.0 * std::sqrt(p_[kW][kW]) + 0.5) {
      count_event(s.gyro_z_rad_s * w < 0 ? "gyro_inverted" : "gyro_implausible");
      return false;
    }
  }
  return true;
}

void QuadratureTracker::update_gyro(double t, double interval) {
  if (!have_bias_) {
    x_[kB] = x_[kW] - gyro_;
    for (int i = 0; i < kN; ++i) p_[i][kB] = p_[kB][i] = p_[i][kW];
    p_[kB][kB] = p_[kW][kW] + config_.gyro_noise_rad_s * config_.gyro_noise_rad_s;
    have_bias_ = true;
  }
  // PX4 reports the gyro averaged over the IMU interval: the rate at the centre of the window,
  // w(t - a) = w - a (c - w) / tau (a = gyro_lag()).
  const double k = gyro_lag(interval) / config_.rate_time_constant_s;
  const Row<3> h{{kW, kC, kB}, {1 + k, -k, -1.0}};
  const double r = config_.gyro_noise_rad_s * config_.gyro_noise_rad_s;
  const double innovation = gyro_ - ((1 + k) * x_[kW] - k * x_[kC] - x_[kB]);
  double nis = update(innovation, h, r);
  if (nis > config_.gate_sigma * config_.gate_sigma) {
    // A gyro inside its range is not wrong (inversion is screened before): the rate moved faster
    // than the model allowed. Widen the rate and its target by the surprise and take the reading.
    count_event("gyro_jump");
    const double add = innovation * innovation;
    p_[kW][kW] += add;
    p_[kC][kC] += add;
    p_[kW][kC] += add;
    p_[kC][kW] += add;
    manoeuvre_until_ = t + config_.manoeuvre_hold_s;
    nis = update(innovation, h, r);
  }
  note_innovation(std::min(nis, 9.0), t);
}

void QuadratureTracker::update_centripetal(const ImuInput& s, double t) {
  const double z = centripetal_.project(s.accel_x, s.accel_y);
  const double r = centripetal_.radius_m();
  const double w = x_[kW];
  double sp = 0, cp = 0;
  sincos_fast(x_[kPsi], sp, cp);
  // (Not differentiated in psi: the gravity terms are unknown, they must not steer the heading.)
  const double h_w = 2.0 * r * w;
  const Row<4> h{{kW, kE, kGc, kGs}, {h_w, 1.0, cp, sp}};
  const double innovation = z - (r * w * w + x_[kE] + x_[kGc] * cp + x_[kGs] * sp);
  const double noise = accel_noise_m_s2();
  double var = 0;  // innovation variance h P h' + r
  double nis = update(innovation, h, noise * noise, &var);
  const double hph = var - noise * noise;
  if (nis > config_.gate_sigma * config_.gate_sigma) {
    // Either an outlier (a knock) or the rate jumped. Two surprises in a row with the same sign:
    // a jump; widen the rate and its target by the implied change and take the reading.
    const int sign = innovation > 0 ? 1 : -1;
    accel_surprises_ = (accel_surprise_sign_ == sign) ? accel_surprises_ + 1 : 1;
    accel_surprise_sign_ = sign;
    if (accel_surprises_ < 2 || std::abs(h_w) < 1e-6) {
      count_event("accel_gated");
      return;
    }
    count_event("accel_jump");
    const double dw = innovation / h_w;
    const double add = dw * dw;
    p_[kW][kW] += add;
    p_[kC][kC] += add;
    p_[kW][kC] += add;
    p_[kC][kW] += add;
    manoeuvre_until_ = t + config_.manoeuvre_hold_s;
    nis = update(innovation, h, noise * noise);
  }
  accel_surprises_ = 0;
  // Innovation variance minus the state's share estimates the measurement noise.
  accel_var_ += 0.002 * (std::max(innovation * innovation - hph, 0.0) - accel_var_);
  note_innovation(nis, t);
}

void QuadratureTracker::update_mag(double t, double phase, const MagTiming::Estimate& when) {
  // The timing model (re)started: its instants may have moved. If this sample no longer fits,
  // take the heading from it (below); otherwise carry on.
  const bool timing_restarted = timing_.generation() != timing_generation_;
  timing_generation_ = timing_.generation();
  // The timing offset measured against the gyro (timing_calibrator.hpp, fed in add_screened) is
  // applied to every sample; d is what remains unknown of it, with the calibrator's variance.
  // As the iron calibration matures (fits 16, 32, 64, 128, then every 1024), earlier runs are
  // re-evaluated with it. (Doubling up to 1024 fits, as before, cost a sixth of the estimator's
  // time in the rig's two minutes for no accuracy figure: the late ones re-fit long runs whose
  // harmonics already absorb what a better iron fit changes. Starting at 128 instead made the
  // heading with a 150 Hz magnetometer worse: the early ones matter.)
  if (iron_.fits() >= next_refresh_fits_) {
    calib_.refresh(unit_of());
    next_refresh_fits_ = next_refresh_fits_ < kLastDoublingFits ? 2 * next_refresh_fits_ : next_refresh_fits_ + kRefreshFits;
  }
  const double prior = (when.from_grid ? when.range_s * when.range_s / 12.0 : 0.0) +
                       config_.mag_latency_sd_s * config_.mag_latency_sd_s;
  const double offset = calib_.offset_s(prior);
  if (std::abs(offset - applied_offset_) > 10e-6) {
    const double jump = std::abs(x_[kW] * (offset - applied_offset_));
    applied_offset_ = offset;
    if (jump > 2.0 * phase_noise_rad()) {
      rebase_phase(phase, when.age_s + applied_offset_, prior);
      count_event("timing_calibrated");
    }
  }
  const double var_d = calib_.variance_s2(prior);
  if (p_[kD][kD] > var_d) {
    const double f = std::sqrt(var_d / p_[kD][kD]);
    for (int i = 0; i < kN; ++i) {
      p_[i][kD] *= f;
      p_[kD][i] *= f;
    }
  }
  const double lag = when.age_s + applied_offset_ + x_[kD];
  const double w = x_[kW];
  // psi(t - lag) = psi - w lag + (dw/dt) lag^2 / 2, dw/dt = (c - w) / tau.
  const double k = 0.5 * lag * lag / config_.rate_time_constant_s;
  const Row<4> h{{kPsi, kW, kC, kD}, {1.0, -lag - k, k, -w}};
  const double predicted = x_[kPsi] - lag * w + k * (x_[kC] - w);
  const double innovation = wrap_pi_fast(phase - predicted);
  const double noise = phase_noise_rad();
  // The grid's jitter (or, without a grid, the whole interval) is noise of each sample.
  const double per_sample = when.from_grid ? timing_.jitter_s() * timing_.jitter_s() / 3.0 : when.var_s2;
  const double nis = update(innovation, h, noise * noise + w * w * per_sample);
  if (nis > config_.gate_sigma * config_.gate_sigma) {
    if (timing_restarted) {
      rebase_phase(phase, when.age_s + applied_offset_, when.from_grid ? when.range_s * when.range_s / 12.0 : 0.0);
      count_event("timing_rebase");
      return;
    }
    count_event("mag_gated");
    if (++outliers_ > config_.max_outliers) lose("lock_lost");
    return;
  }
  outliers_ = 0;
  note_innovation(nis, t);
  if (state_ != State::Tracking && ++good_updates_ >= config_.lock_updates) {
    state_ = State::Tracking;
    north_.reset();
    count_event("locked");
  }
}

void QuadratureTracker::add_screened(const ImuInput& s) {
  if (!have_t0_) {
    have_t0_ = true;
    t0_ns_ = s.t_ns;
  }
  const double t = ns_to_s(s.t_ns - t0_ns_);
  const MagTiming::Estimate when = timing_.update(t, s.mag_fresh);
  const double interval = t - last_imu_t_;
  if (running_ && interval > config_.gap_s) lose("imu_gap");
  last_imu_t_ = t;
  if (running_) predict(t - t_);
  t_ = t;
  // The timing offset is learnt from rate changes, but not from violent ones (a spin-up: errors of
  // the rate model there would pass for an offset).
  correct_timing_ = config_.estimate_timing && running_ &&
                    std::abs(x_[kC] - x_[kW]) / config_.rate_time_constant_s < config_.timing_max_rate_change;

  gyro_ = s.gyro_z_rad_s;
  const bool usable = gyro_usable(s);
  saturated_ = !usable;
  if (usable && s.gyro_fresh && config_.use_centripetal && s.accel_fresh) {
    const double w = gyro_ + (have_bias_ ? x_[kB] : 0.0);
    const double lim = 0.98 * config_.accel_range_m_s2;
    if (std::abs(w) > hz_to_rad_s(config_.min_spin_hz) && std::abs(s.accel_x) < lim && std::abs(s.accel_y) < lim) {
      centripetal_.learn(w, s.accel_x, s.accel_y);
    }
  }
  // The timing calibrator runs on its own whenever the gyro is trusted, from the first sample:
  // a spin-up is its best input (the rate changes most), and it comes before the filter locks.
  // It keeps the raw readings, so the iron fit need not exist yet.
  calib_.on_gyro(t, interval, gyro_, usable && s.gyro_fresh, unit_of());
  if (running_ && usable && s.gyro_fresh) update_gyro(t, std::min(interval, 0.1));
  if (running_ && config_.use_centripetal && s.accel_fresh && centripetal_.valid()) {
    const double lim = 0.98 * config_.accel_range_m_s2;
    if (std::abs(s.accel_x) < lim && std::abs(s.accel_y) < lim) update_centripetal(s, t);
  }

  if (!s.mag_fresh) return;
  if (usable && s.gyro_fresh) {
    calib_.on_mag(t, when.age_s + gyro_lead(), s.mag_x, s.mag_y, gyro_ + (have_bias_ ? x_[kB] : 0.0), when.range_s,
                  when.shift_s, unit_of());
  }
  if (running_ && t - last_mag_t_ > config_.gap_s) lose("mag_gap");
  last_mag_t_ = t;
  if (!running_ || std::abs(x_[kW]) > hz_to_rad_s(config_.min_spin_hz)) iron_.add(s.mag_x, s.mag_y);
  if (!iron_.valid()) return;
  double ux = 0, uy = 0;
  iron_.apply(s.mag_x, s.mag_y, ux, uy);
  const double radial = std::sqrt(ux * ux + uy * uy) - 1.0;  // (near 1: no overflow for hypot to avoid)
  const double phase = atan2_fast(-uy, ux);
  if (!running_) {
    acquire(t, phase, when.age_s, when.from_grid ? when.range_s * when.range_s / 12.0 : 0.0);
    return;
  }
  radial_var_ += 0.01 * (radial * radial - radial_var_);
  update_mag(t, phase, when);
}

void QuadratureTracker::acquire(double t, double phase, double age, double age_var) {
  acq_.push_back({t - age, phase});
  while (acq_.size() > 6) acq_.pop_front();
  if (acq_.size() < 5) return;

  // Rate from consecutive phase increments.
  std::vector<double> rates;
  double dt_sum = 0;
  for (std::size_t i = 1; i < acq_.size(); ++i) {
    const double dt = acq_[i].t - acq_[i - 1].t;
    if (dt <= 0) return;
    rates.push_back(wrap_pi(acq_[i].phase - acq_[i - 1].phase) / dt);
    dt_sum += dt;
  }
  std::sort(rates.begin(), rates.end());
  const double spread = rates.back() - rates.front();
  double w = rates[rates.size() / 2];
  const double mean_dt = dt_sum / static_cast<double>(rates.size());
  // Consistent enough? (The phase noise makes each increment's rate uncertain by sqrt(2) sigma / dt;
  // a trusted gyro does not need the increments to agree, only to pick the alias.)
  const double tolerance = std::max(0.5 * kTwoPi, 8.0 * std::sqrt(2.0) * phase_noise_rad() / mean_dt);
  if (saturated_ && spread > tolerance) return;
  const double alias = kTwoPi / mean_dt;  // one extra turn per sample

  // A trusted gyro gives the rate (the increments only confirm it: one alias must agree); a
  // clipped one gives a lower bound that resolves aliasing.
  const double range = config_.gyro_range_rad_s * (1.0 - config_.gyro_margin);
  if (!saturated_) {
    const double wg = gyro_ + (have_bias_ ? x_[kB] : 0.0);
    const double n = std::round((wg - w) / alias);
    if (std::abs(w + n * alias - wg) < 3.0 + spread) {
      w = wg;
    } else if (spread > tolerance) {
      w = wg;  // the increments are too noisy to say anything: the gyro alone
    } else {
      count_event("gyro_inconsistent");
    }
  } else if (gyro_ != 0.0) {
    const double sign = gyro_ > 0 ? 1.0 : -1.0;
    while (sign * w < 0.95 * range) w += sign * alias;
  }

  const double noise = phase_noise_rad();
  running_ = true;
  state_ = State::Initialising;
  const double keep_b = x_[kB], keep_bvar = p_[kB][kB];
  for (auto& v : x_) v = 0;
  for (auto& row : p_)
    for (auto& v : row) v = 0;
  x_[kW] = w;
  x_[kC] = w;
  p_[kW][kW] = std::pow(std::max(spread, 2.0 * noise / mean_dt), 2);
  p_[kC][kC] = p_[kW][kW] + 1.0;
  p_[kW][kC] = p_[kC][kW] = p_[kW][kW];
  if (!saturated_) {
    // The rate is the gyro's: its uncertainty is the bias's.
    x_[kB] = have_bias_ ? keep_b : 0.0;
    const double vb = have_bias_ ? std::max(keep_bvar, 1e-6) : config_.gyro_bias_prior * config_.gyro_bias_prior;
    have_bias_ = true;
    p_[kW][kW] = vb + config_.gyro_noise_rad_s * config_.gyro_noise_rad_s;
    p_[kC][kC] = p_[kW][kW] + 1.0;
    p_[kW][kC] = p_[kC][kW] = p_[kW][kW];
    p_[kB][kB] = vb;
    p_[kW][kB] = p_[kB][kW] = vb;
    p_[kC][kB] = p_[kB][kC] = vb;
  } else {
    x_[kB] = keep_b;
    p_[kB][kB] = have_bias_ ? std::max(keep_bvar, 1e-4) : 1.0;
  }
  x_[kPsi] = acq_.back().phase + w * (t - acq_.back().t);
  rebase_phase(phase, age, age_var);
  p_[kE][kE] = 0.25;
  p_[kGc][kGc] = p_[kGs][kGs] = 0.25;
  good_updates_ = 0;
  outliers_ = 0;
  nis_mean_ = 1.0;
  manoeuvre_until_ = t + config_.manoeuvre_hold_s;
  acq_.clear();
  count_event("acquired");
}

RateOutput QuadratureTracker::tick(std::int64_t t_ns) {
  RateOutput out;
  out.t_ns = t_ns;
  out.method = Method::Own;
  out.gyro_saturated = saturated_;
  out.gyro_bias_rad_s = x_[kB];
  const double t = have_t0_ ? ns_to_s(t_ns - t0_ns_) : 0.0;
  if (running_ && (t - last_mag_t_ > config_.gap_s || t - last_imu_t_ > config_.gap_s)) {
    lose(t - last_imu_t_ > config_.gap_s ? "imu_gap" : "mag_gap");
  }
  if (!running_) {
    out.state = state_;
    // Not locked: the gyro if it can be trusted, else the last tracked rate (with a variance that
    // says how little that is worth).
    if (!saturated_) {
      out.rate_rad_s = gyro_ + (have_bias_ ? x_[kB] : 0.0);
      out.rate_variance = p_[kB][kB] + config_.gyro_noise_rad_s * config_.gyro_noise_rad_s;
    } else {
      out.rate_rad_s = x_[kW];
      out.rate_variance = p_[kW][kW] + 100.0;
    }
    out.heading_variance = kPi * kPi;
    out.revolution = north_.count();
    return out;
  }
  // Extrapolate to the tick (the prediction step on a copy; the filter is not touched).
  // (Not through the prediction's cache: a tick's offset from the last sample is rarely the same twice.)
  const double dt = t - t_;
  const double tau = config_.rate_time_constant_s;
  const double beta = std::exp(-dt / tau);
  const double f01 = tau * (1.0 - beta), f02 = dt - f01, f11 = beta, f12 = 1.0 - beta;
  const double psi = x_[kPsi] + f01 * x_[kW] + f02 * x_[kC];
  const double w = f11 * x_[kW] + f12 * x_[kC];
  const double var_psi = p_[0][0] + f01 * f01 * p_[1][1] + f02 * f02 * p_[2][2] + 2 * f01 * p_[0][1] +
                         2 * f02 * p_[0][2] + 2 * f01 * f02 * p_[1][2];
  const double var_w = f11 * f11 * p_[1][1] + f12 * f12 * p_[2][2] + 2 * f11 * f12 * p_[1][2];
  out.state = state_;
  out.rate_rad_s = w;
  out.rate_variance = var_w;
  out.heading_rad = wrap_2pi_fast(psi);
  out.heading_variance = var_psi;
  out.heading_valid = state_ == State::Tracking;
  out.revolution = out.heading_valid ? north_.update(out.heading_rad) : north_.count();
  return out;
}

}  // namespace flydar::rate
