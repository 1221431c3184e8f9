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
  if (p.device_s - bucket_start_s_ >= config_.bucket_s && current_) {
    minima_.push_back(*current_);
    while (static_cast<int>(minima_.size()) > config_.window_buckets) minima_.pop_front();
    current_.reset();
    bucket_start_s_ = p.device_s;
  }
  if (!current_ || p.offset_s < current_->offset_s) current_ = p;
  refit();

  std::int64_t mapped = map(device_ns);
  if (mapped > arrival_host_ns) {
    ++stats_.clamped;
    mapped = arrival_host_ns;
  }
  return mapped;
}

void ClockMapper::refit() {
  // Points: finished-bucket minima plus the open bucket's minimum.
  const std::size_t n = minima_.size() + (current_ ? 1 : 0);
  auto at = [&](std::size_t i) -> const Point& { return i < minima_.size() ? minima_[i] : *current_; };
  if (minima_.size() < 2) {
    // Not enough span for a drift: offset is the lowest seen.
    double lo = at(0).offset_s;
    for (std::size_t i = 1; i < n; ++i) lo = std::min(lo, at(i).offset_s);
    intercept_s_ = lo;
    slope_ = 0.0;
  } else {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sx += at(i).device_s;
      sy += at(i).offset_s;
    }
    const double mx = sx / static_cast<double>(n), my = sy / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = at(i).device_s - mx;
      sxx += dx * dx;
      sxy += dx * (at(i).offset_s - my);
    }
    slope_ = sxx > 0 ? sxy / sxx : 0.0;
    // The line through the centroid sits inside the envelope; lower it onto the envelope so the
    // least-delayed samples lie on it.
    double shift = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double resid = at(i).offset_s - (my + slope_ * (at(i).device_s - mx));
      shift = std::min(shift, resid);
    }
    intercept_s_ = my - slope_ * mx + shift;
  }
  stats_.drift_ppm = slope_ * 1e6;
}

std::int64_t ClockMapper::map(std::int64_t device_ns) const {
  const double d = ns_to_s(device_ns - origin_device_ns_);
  const double offset = intercept_s_ + slope_ * d;
  return origin_host_ns_ + (device_ns - origin_device_ns_) + s_to_ns(offset);
}

}  // namespace flydar
