#include "flydar/rate_estimator/mag_timing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flydar::rate {

MagTiming::MagTiming(const MagTimingConfig& config) : config_(config) {}

void MagTiming::reset() {
  const auto r = restarts_;
  const auto g = generation_;
  *this = MagTiming(config_);
  restarts_ = r;
  generation_ = g + 1;
}

void MagTiming::restart() {
  seed_.clear();
  nv_ = 0;
  have_centre_ = false;
  ++restarts_;
  ++generation_;
}

double MagTiming::period_s() const { return nv_ == 0 ? 0.0 : period_; }

// Event i: lo < offset + (i - i0) * period <= hi (widened by the jitter). The polygon is clipped by
// that strip in one pass (Sutherland-Hodgman against its two parallel lines): each edge keeps its
// start if inside and adds its crossings of the two lines in the order it meets them.
bool MagTiming::clip(const Event& e) {
  const double k = static_cast<double>(e.index - ref_index_);
  const double lower = e.lo - config_.jitter_s, upper = e.hi + config_.jitter_s;
  const std::size_t n = nv_;
  if (n == 0) return false;
  std::size_t m = 0;
  bool full = false;
  // The new polygon's range of instants for this event comes out on the way.
  double g_lo = std::numeric_limits<double>::infinity(), g_hi = -g_lo;
  auto put = [&](const Vertex& v, double g) {
    g_lo = std::min(g_lo, g);
    g_hi = std::max(g_hi, g);
    if (m < kMaxVertices) {
      scratch_[m++] = v;
    } else {
      full = true;
    }
  };
  auto cross = [&](const Vertex& p, const Vertex& q, double fp, double fq) {
    const double s = fp / (fp - fq);
    const Vertex v{p.period + s * (q.period - p.period), p.offset + s * (q.offset - p.offset)};
    put(v, v.offset + k * v.period);
  };
  const double g0 = poly_[0].offset + k * poly_[0].period;
  double gp = g0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vertex& p = poly_[i];
    const Vertex& q = poly_[i + 1 == n ? 0 : i + 1];
    const double gq = i + 1 == n ? g0 : q.offset + k * q.period;
    if (gp <= upper && gp >= lower) put(p, gp);
    const double up = gp - upper, uq = gq - upper;  // > 0: above the strip
    const double lp = lower - gp, lq = lower - gq;  // > 0: below it
    const bool cross_up = (up < 0 && uq > 0) || (up > 0 && uq < 0);
    const bool cross_low = (lp < 0 && lq > 0) || (lp > 0 && lq < 0);
    if (cross_up && cross_low) {
      // Through the whole strip: the line it meets first comes first.
      if (gp > gq) {
        cross(p, q, up, uq);
        cross(p, q, lp, lq);
      } else {
        cross(p, q, lp, lq);
        cross(p, q, up, uq);
      }
    } else if (cross_up) {
      cross(p, q, up, uq);
    } else if (cross_low) {
      cross(p, q, lp, lq);
    }
    gp = gq;
  }
  // (The polygon keeps few vertices, about 7 in the simulator's runs: each event's strip has a
  // new slope and the older binding constraints fall away. Should it ever need more than
  // kMaxVertices, the model restarts as on an inconsistency, counted in restarts().)
  std::copy_n(scratch_.begin(), m, poly_.begin());
  nv_ = m;
  clip_lo_ = g_lo;
  clip_hi_ = g_hi;
  if (m < 3 || full) return false;
  double sum = 0;
  for (std::size_t i = 0; i < m; ++i) sum += poly_[i].period;
  period_ = sum / static_cast<double>(m);
  return true;
}

void MagTiming::start_polygon() {
  const Event& a = seed_.front();
  const Event& b = seed_.back();
  const double guess = (0.5 * (b.lo + b.hi) - 0.5 * (a.lo + a.hi)) / static_cast<double>(b.index - a.index);
  ref_index_ = a.index;
  const double j = config_.jitter_s;
  poly_[0] = {guess * (1 - config_.period_span), a.lo - j};
  poly_[1] = {guess * (1 + config_.period_span), a.lo - j};
  poly_[2] = {guess * (1 + config_.period_span), a.hi + j};
  poly_[3] = {guess * (1 - config_.period_span), a.hi + j};
  nv_ = 4;
  for (const Event& e : seed_) {
    if (!clip(e)) {
      restart();
      return;
    }
  }
  start_t_ = a.lo;
  ++generation_;
}

MagTiming::Estimate MagTiming::update(double t_s, bool mag_fresh) {
  if (!have_prev_) {
    have_prev_ = true;
    prev_t_ = t_s;
    return {0.0, 1e-5, false};  // no interval yet: a few milliseconds of doubt
  }
  const double lo = prev_t_, hi = t_s;
  prev_t_ = t_s;
  fresh_fraction_ += 0.02 * ((mag_fresh ? 1.0 : 0.0) - fresh_fraction_);
  interval_mean_ = interval_mean_ > 0 ? interval_mean_ + 0.02 * ((hi - lo) - interval_mean_) : hi - lo;
  if (!mag_fresh) return {};
  const double len = hi - lo;
  const Estimate fallback{0.5 * len, len * len / 12.0, false, len};
  if (fresh_fraction_ > config_.dense_fraction) {
    if (!seed_.empty() || nv_ > 0) restart();
    return fallback;
  }

  if (nv_ == 0) {
    // Number the events. A magnetometer slower than the IMU puts at most one sample in each IMU
    // interval, so consecutive fresh events are consecutive samples unless more than a period plus
    // an interval separates them (a lost sample). The period is guessed from how often messages
    // are fresh (rate_mag = fresh fraction x rate_imu).
    std::int64_t index = 0;
    if (!seed_.empty()) {
      const Event& last = seed_.back();
      const double spacing = hi - last.hi;
      const double period_guess = interval_mean_ / std::max(fresh_fraction_, 1e-3);
      index = last.index + (spacing < period_guess + 1.1 * interval_mean_
                                ? 1
                                : std::max<std::int64_t>(1, std::llround(spacing / period_guess)));
    }
    seed_.push_back({index, lo, hi});
    last_index_ = index;
    if (static_cast<int>(seed_.size()) >= config_.min_events) start_polygon();
    // The grid's period must agree with the fresh fraction: a wrong numbering can make a grid at the
    // IMU's own period look consistent.
    if (nv_ > 0) {
      const double guess = interval_mean_ / std::max(fresh_fraction_, 1e-3);
      if (std::abs(period_s() - guess) > 0.15 * guess) restart();
    }
    return fallback;
  }

  // Number by the grid: the next instant is a period after the last event's (its range came out of
  // that event's clip; the polygon's periods agree to far below the IMU interval, so this is
  // the centre of the range the polygon allows for index last_index_ + 1, without a pass over it).
  const double period = period_s();
  const double next = 0.5 * (clip_lo_ + clip_hi_) + period;
  const std::int64_t index = last_index_ + 1 + std::max<std::int64_t>(0, std::llround((hi - next) / period - 0.5));
  const Event e{index, lo, hi};
  const double step = period * static_cast<double>(index - last_index_);
  if (!clip(e) || t_s - start_t_ > config_.max_history_s) {
    // Inconsistent with everything so far: start again from this event.
    restart();
    seed_.push_back({0, lo, hi});
    last_index_ = 0;
    return fallback;
  }
  last_index_ = index;
  const double glo = clip_lo_, ghi = clip_hi_;  // the range the clipped polygon allows for index
  Estimate est;
  const double centre = 0.5 * (glo + ghi);
  est.age_s = std::clamp(t_s - centre, -config_.jitter_s, len + config_.jitter_s);
  // The range is at least the jitter allowance wide; within the message interval it cannot be wider.
  const double width = std::min(ghi - glo, len + 2 * config_.jitter_s);
  est.var_s2 = width * width / 12.0;
  est.range_s = width;
  // The centre's departure from a regular advance since the previous event: how far the estimate of
  // the grid moved (the true instants advance by the period; jitter aside).
  est.shift_s = have_centre_ ? centre - last_centre_ - step : 0.0;
  last_centre_ = centre;
  have_centre_ = true;
  est.from_grid = true;
  return est;
}

}  // namespace flydar::rate
