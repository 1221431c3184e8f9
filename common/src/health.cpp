#include "flydar/common/health.hpp"

#include <algorithm>
#include <cmath>

namespace flydar {
namespace {
constexpr std::size_t kReservoir = 8192;
}

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  std::size_t idx = rank < 1 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(idx, v.size() - 1)];
}

void HealthCounters::in(std::uint64_t n) {
  std::lock_guard lock(mutex_);
  totals_.samples_in += n;
}
void HealthCounters::out(std::uint64_t n) {
  std::lock_guard lock(mutex_);
  totals_.samples_out += n;
}
void HealthCounters::reject(const std::string& reason, std::uint64_t n) {
  std::lock_guard lock(mutex_);
  totals_.rejected += n;
  totals_.rejected_by_reason[reason] += n;
}
void HealthCounters::drop(const std::string& reason, std::uint64_t n) {
  std::lock_guard lock(mutex_);
  totals_.dropped += n;
  totals_.dropped_by_reason[reason] += n;
}
void HealthCounters::status(int level, std::string message) {
  std::lock_guard lock(mutex_);
  totals_.level = level;
  totals_.message = std::move(message);
}

void HealthCounters::latency_s(double seconds) {
  if (!std::isfinite(seconds)) return;
  const double ms = seconds * 1e3;
  std::lock_guard lock(mutex_);
  ++period_latency_seen_;
  totals_.latency_max_ms = std::max(totals_.latency_max_ms, ms);
  if (period_latency_ms_.size() < kReservoir) {
    period_latency_ms_.push_back(ms);
  } else {
    // Reservoir sampling keeps the period's percentiles unbiased with bounded memory.
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 7;
    rng_ ^= rng_ << 17;
    const std::uint64_t j = rng_ % period_latency_seen_;
    if (j < kReservoir) period_latency_ms_[j] = ms;
  }
}

HealthSnapshot HealthCounters::totals() const {
  std::lock_guard lock(mutex_);
  return totals_;
}

HealthSnapshot HealthCounters::snapshot_and_reset_period() {
  std::lock_guard lock(mutex_);
  HealthSnapshot s = totals_;
  s.latency_count = period_latency_seen_;
  s.latency_max_ms = 0.0;
  if (!period_latency_ms_.empty()) {
    s.latency_p50_ms = percentile(period_latency_ms_, 0.50);
    s.latency_p99_ms = percentile(period_latency_ms_, 0.99);
    s.latency_max_ms = period_latency_ms_.back();  // sorted by percentile()
  }
  period_latency_ms_.clear();
  period_latency_seen_ = 0;
  totals_.latency_max_ms = 0.0;
  return s;
}

}  // namespace flydar
