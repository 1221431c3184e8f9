#include "flydar/eval_rate/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

namespace flydar::eval {
namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
double wrap_pi(double a) {
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - std::numbers::pi;
}
}  // namespace

TruthSeries::TruthSeries(std::vector<double> t_s, std::vector<double> rate_hz, std::vector<double> heading_rad,
                         std::vector<double> command_hz)
    : t_(std::move(t_s)), rate_(std::move(rate_hz)), command_(std::move(command_hz)) {
  unwrapped_.resize(heading_rad.size());
  double acc = 0;
  for (std::size_t i = 0; i < heading_rad.size(); ++i) {
    if (i == 0) {
      acc = heading_rad[0];
    } else {
      acc += wrap_pi(heading_rad[i] - heading_rad[i - 1]);
    }
    unwrapped_[i] = acc;
  }
}

std::size_t TruthSeries::index(double t, double& f) const {
  if (t <= t_.front()) {
    f = 0;
    return 0;
  }
  if (t >= t_.back()) {
    f = 0;
    return t_.size() - 1;
  }
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin()) - 1;
  f = (t - t_[i]) / (t_[i + 1] - t_[i]);
  return i;
}

double TruthSeries::rate_hz(double t) const {
  double f = 0;
  const std::size_t i = index(t, f);
  return f == 0 ? rate_[i] : rate_[i] * (1 - f) + rate_[i + 1] * f;
}

double TruthSeries::heading_rad(double t) const {
  if (unwrapped_.empty()) return NAN;
  double f = 0;
  const std::size_t i = index(t, f);
  const double u = f == 0 ? unwrapped_[i] : unwrapped_[i] * (1 - f) + unwrapped_[i + 1] * f;
  double h = std::fmod(u, kTwoPi);
  return h < 0 ? h + kTwoPi : h;
}

double TruthSeries::command_hz(double t) const {
  if (command_.empty()) return NAN;
  double f = 0;
  return command_[index(t, f)];
}

std::pair<double, double> TruthSeries::active_window(double min_hz, double settle_s) const {
  if (command_.empty()) return {t_.front(), t_.back()};
  double first = NAN, last = NAN;
  for (std::size_t i = 0; i < command_.size(); ++i) {
    if (command_[i] > min_hz) {
      if (std::isnan(first)) first = t_[i];
      last = t_[i];
    }
  }
  if (std::isnan(first)) return {t_.front(), t_.back()};
  return {first + settle_s, last};
}

std::vector<std::pair<double, double>> TruthSeries::command_steps(double min_step_hz) const {
  std::vector<std::pair<double, double>> steps;
  if (command_.empty()) return steps;
  double level = command_.front();
  for (std::size_t i = 1; i < command_.size(); ++i) {
    if (std::abs(command_[i] - level) >= min_step_hz) {
      steps.emplace_back(t_[i], command_[i] - level);
      level = command_[i];
    }
  }
  return steps;
}

Metrics compute_metrics(const EstimateSeries& est, const TruthSeries& truth, const MetricsConfig& config) {
  Metrics m;
  m.ticks = est.t_s.size();
  if (est.t_s.empty() || truth.empty()) return m;

  // Steady instants of the truth: range of the true rate over the preceding window (monotonic deques).
  const auto& tt = truth.times();
  const auto& tr = truth.rates();
  std::vector<std::uint8_t> steady_truth(tt.size(), 0);
  std::deque<std::size_t> lo, hi;
  std::size_t start = 0;
  for (std::size_t i = 0; i < tt.size(); ++i) {
    while (!lo.empty() && tr[lo.back()] >= tr[i]) lo.pop_back();
    while (!hi.empty() && tr[hi.back()] <= tr[i]) hi.pop_back();
    lo.push_back(i);
    hi.push_back(i);
    while (tt[i] - tt[start] > config.steady_window_s) ++start;
    while (lo.front() < start) lo.pop_front();
    while (hi.front() < start) hi.pop_front();
    const bool full = tt[i] - tt.front() >= config.steady_window_s;
    steady_truth[i] = full && (tr[hi.front()] - tr[lo.front()] < config.steady_tol_hz);
  }
  auto steady_at = [&](double t) {
    const auto it = std::upper_bound(tt.begin(), tt.end(), t);
    if (it == tt.begin()) return false;
    return steady_truth[static_cast<std::size_t>(it - tt.begin()) - 1] != 0;
  };

  std::size_t first = est.t_s.size();
  for (std::size_t i = 0; i < est.t_s.size(); ++i) {
    if (est.tracking[i]) {
      first = i;
      break;
    }
  }
  if (first == est.t_s.size()) return m;
  m.first_lock_s = est.t_s[first] - est.t_s.front();
  m.max_abs_rate_hz = 0;

  double se = 0, sh = 0, bh = 0;
  std::size_t n = 0, nh = 0, tracking = 0;
  // Steady segments.
  double seg_sum = 0, seg_sq = 0, all_bias = 0;
  std::size_t seg_n = 0;
  double pooled = 0;
  auto close_segment = [&] {
    if (seg_n > 1) pooled += seg_sq - seg_sum * seg_sum / static_cast<double>(seg_n);
    seg_sum = seg_sq = 0;
    seg_n = 0;
  };
  double steady_sq = 0;
  std::vector<double> err(est.t_s.size(), 0.0);
  const double from = std::isnan(config.from_s) ? -std::numeric_limits<double>::infinity() : config.from_s;
  const double to = std::isnan(config.to_s) ? std::numeric_limits<double>::infinity() : config.to_s;
  for (std::size_t i = first; i < est.t_s.size(); ++i) {
    const double t = est.t_s[i];
    if (t > truth.end() || t > to) break;
    if (t < from) continue;
    const double e = est.rate_hz[i] - truth.rate_hz(t);
    err[i] = e;
    se += e * e;
    m.max_abs_rate_hz = std::max(m.max_abs_rate_hz, std::abs(e));
    ++n;
    if (est.tracking[i]) ++tracking;
    if (steady_at(t)) {
      ++m.steady_ticks;
      steady_sq += e * e;
      all_bias += e;
      seg_sum += e;
      seg_sq += e * e;
      ++seg_n;
    } else {
      close_segment();
    }
    if (est.tracking[i] && est.heading_valid[i]) {
      const double eh = wrap_pi(est.heading_rad[i] - truth.heading_rad(t));
      sh += eh * eh;
      bh += eh;
      ++nh;
    }
  }
  close_segment();
  if (n) {
    m.rms_rate_hz = std::sqrt(se / static_cast<double>(n));
    m.tracking_fraction = static_cast<double>(tracking) / static_cast<double>(n);
  }
  if (m.steady_ticks) {
    const auto ns = static_cast<double>(m.steady_ticks);
    m.steady_rms_hz = std::sqrt(steady_sq / ns);
    m.steady_bias_hz = all_bias / ns;
    m.steady_std_hz = std::sqrt(std::max(pooled, 0.0) / ns);
  }
  if (nh) {
    m.heading_rms_deg = std::sqrt(sh / static_cast<double>(nh)) * 180.0 / std::numbers::pi;
    m.heading_bias_deg = bh / static_cast<double>(nh) * 180.0 / std::numbers::pi;
  }

  // Settling after each command step.
  const auto steps = truth.command_steps(config.min_step_hz);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const double ts = steps[k].first;
    if (ts < from || ts > to) continue;
    const double te = k + 1 < steps.size() ? steps[k + 1].first : std::min(truth.end(), est.t_s.back());
    const double tol = config.settle_fraction * std::abs(steps[k].second);
    double last_bad = ts;
    bool any = false, bad_at_end = false;
    for (std::size_t i = first; i < est.t_s.size(); ++i) {
      const double t = est.t_s[i];
      if (t < ts) continue;
      if (t >= te) break;
      any = true;
      bad_at_end = std::abs(err[i]) >= tol;
      if (bad_at_end) last_bad = t;
    }
    m.settling_s.push_back(!any || bad_at_end ? std::numeric_limits<double>::quiet_NaN() : last_bad - ts);
  }
  std::vector<double> ok;
  for (double s : m.settling_s)
    if (std::isfinite(s)) ok.push_back(s);
  if (!ok.empty()) {
    std::sort(ok.begin(), ok.end());
    m.settling_median_s = ok[ok.size() / 2];
  } else {
    m.settling_median_s = std::numeric_limits<double>::quiet_NaN();
  }
  return m;
}

}  // namespace flydar::eval
