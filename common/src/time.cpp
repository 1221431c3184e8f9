#include "flydar/common/time.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>

namespace flydar {
namespace {

std::int64_t read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSec + ts.tv_nsec;
}

struct HostClockOrigin {
  std::int64_t utc_minus_mono;
  HostClockOrigin() : utc_minus_mono(read_clock(CLOCK_REALTIME) - read_clock(CLOCK_MONOTONIC)) {}
};

const HostClockOrigin& origin() {
  static const HostClockOrigin o;
  return o;
}

}  // namespace

std::int64_t monotonic_now_ns() { return read_clock(CLOCK_MONOTONIC); }

std::int64_t host_now_ns() { return monotonic_now_ns() + origin().utc_minus_mono; }

std::string format_utc(std::int64_t utc_ns) {
  const std::time_t secs = static_cast<std::time_t>(utc_ns / kNsPerSec);
  const auto ms = static_cast<int>((utc_ns % kNsPerSec) / kNsPerMs);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

ClockMapper::ClockMapper(const Config& config) : config_(config) {}

void ClockMapper::reset() {
  have_origin_ = false;
  minima_.clear();
  current_.reset();
  intercept_s_ = 0.0;
  slope_ = 0.0;
  stats_.drift_ppm = 0.0;
}

std::int64_t ClockMapper::update(std::int64_t device_ns, std::int64_t arrival_host_ns) {
  arrival_host_ns -= s_to_ns(config_.min_latency_s);
  if (have_origin_) {
    const std::int64_t jump = device_ns - last_device_ns_;
    if (jump < 0 || jump > s_to_ns(config_.reset_jump_s)) {
      ++stats_.resets;
      reset();
    }
  }
  if (!have_origin_) {
    have_origin_ = true;
    origin_device_ns_ = device_ns;
    origin_host_ns_ = arrival_host_ns;
    bucket_start_s_ = 0.0;
  }
  last_device_ns_ = device_ns;
  ++stats_.samples;

  const Point p{ns_to_s(device_ns - origin_device_ns_),
                ns_to_s((arrival_host_ns - origin_host_ns_) - (device_ns - origin_device_ns_))};
  bool closed = false;
  if (p.device_s - bucket_start_s_ >= config_.bucket_s && current_) {
    minima_.push_back(*current_);
    while (static_cast<int>(minima_.size()) > config_.window_buckets) minima_.pop_front();
    current_.reset();
    bucket_start_s_ = p.device_s;
    closed = true;
  }
  if (!current_ || p.offset_s < current_->offset_s) current_ = p;
  // Once the line rests on finished windows it changes only when one closes: refitting at every
  // sample would move the mapping with each new minimum of the open window, and those small steps
  // in consecutive stamps read as rate spikes downstream.
  if (closed || minima_.size() < 2) refit();

  // An arrival below the line (less delayed than every window minimum) proves the line too late
  // from here on: lower it onto the arrival, so this stamp and the following ones keep the device's
  // spacing. Clamping this one stamp alone would move it by the gap and the next one back: a
  // one-sample dip of up to ~0.1 ms that reads as timing jitter downstream (the rate estimator's
  // magnetometer timing turned such dips into a 2-4 degree heading error in live runs).
  std::int64_t mapped = map(device_ns);
  if (mapped > arrival_host_ns) {
    ++stats_.clamped;
    intercept_s_ -= ns_to_s(mapped - arrival_host_ns);
    mapped = arrival_host_ns;
  }
  return mapped;
}

// The drift is fitted only over windows spanning this long. Over two windows (1 s) the envelope's
// own scatter (tens of us) passes for hundreds of ppm: the stamps of the first seconds then run
// fast or slow by that much and moved by 0.3 ms within 1.5 s in live runs, just while the rate
// estimator calibrates its magnetometer timing at spin-up. Crystals drift tens of ppm: a flat
// line costs < 0.2 ms over these seconds, and an arrival below it lowers it (update()).
constexpr double kMinDriftSpanS = 5.0;

void ClockMapper::refit() {
  // Points: the finished-bucket minima, plus the open bucket's minimum until two windows exist.
  const bool with_open = current_ && minima_.size() < 2;
  const std::size_t n = minima_.size() + (with_open ? 1 : 0);
  auto at = [&](std::size_t i) -> const Point& { return i < minima_.size() ? minima_[i] : *current_; };
  if (minima_.size() < 2 || minima_.back().device_s - minima_.front().device_s < kMinDriftSpanS) {
    // Not enough span for a drift: offset is the lowest seen.
    double lo = at(0).offset_s;
    for (std::size_t i = 1; i < n; ++i) lo = std::min(lo, at(i).offset_s);
    intercept_s_ = lo;
    slope_ = 0.0;
  } else {
    // The line under every window minimum that lies closest to them in sum (a linear programme
    // whose optimum passes through two of the points: the classic lower-envelope estimate of
    // one-way delay, e.g. Moon, Skelly and Towsley, "Estimation and removal of clock skew from
    // network delay measurements", INFOCOM 1999). Windows delayed as a whole (a stalled sender
    // emitting a burst later) lie above it and do not tilt it, as they would a least-squares fit.
    // Drifts beyond max_drift_ppm are not considered; with no pair within it, a flat line.
    const double max_slope = config_.max_drift_ppm * 1e-6;
    double lo = at(0).offset_s;
    for (std::size_t i = 1; i < n; ++i) lo = std::min(lo, at(i).offset_s);
    double best_cost = 0.0, best_slope = 0.0, best_intercept = lo;
    for (std::size_t i = 0; i < n; ++i) best_cost += at(i).offset_s - lo;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double dx = at(j).device_s - at(i).device_s;
        if (dx <= 0.0) continue;
        const double slope = (at(j).offset_s - at(i).offset_s) / dx;
        if (std::abs(slope) > max_slope) continue;
        const double intercept = at(i).offset_s - slope * at(i).device_s;
        double cost = 0.0;
        bool below = true;
        for (std::size_t k = 0; k < n && below; ++k) {
          const double resid = at(k).offset_s - (intercept + slope * at(k).device_s);
          below = resid >= -1e-9;
          cost += resid;
        }
        if (below && cost < best_cost) {
          best_cost = cost;
          best_slope = slope;
          best_intercept = intercept;
        }
      }
    }
    slope_ = best_slope;
    intercept_s_ = best_intercept;
  }
  stats_.drift_ppm = slope_ * 1e6;
}

std::int64_t ClockMapper::map(std::int64_t device_ns) const {
  const double d = ns_to_s(device_ns - origin_device_ns_);
  const double offset = intercept_s_ + slope_ * d;
  return origin_host_ns_ + (device_ns - origin_device_ns_) + s_to_ns(offset);
}

}  // namespace flydar
