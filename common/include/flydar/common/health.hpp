#pragma once
// Health counters every service keeps: samples in and out, rejections and drops by reason, and
// latency percentiles (measurement instant -> publication) over the last reporting period.
// Thread-safe; no DDS here (common/dds publishes snapshots on flydar/health).
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace flydar {

struct HealthSnapshot {
  std::uint64_t samples_in = 0;
  std::uint64_t samples_out = 0;
  std::uint64_t rejected = 0;
  std::uint64_t dropped = 0;
  std::map<std::string, std::uint64_t> rejected_by_reason;
  std::map<std::string, std::uint64_t> dropped_by_reason;
  double latency_p50_ms = 0.0;   // over the period since the previous snapshot (0 if none)
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
  std::uint64_t latency_count = 0;
  int level = 0;                 // 0 ok, 1 warn, 2 error
  std::string message;
};

class HealthCounters {
 public:
  void in(std::uint64_t n = 1);
  void out(std::uint64_t n = 1);
  void reject(const std::string& reason, std::uint64_t n = 1);
  void drop(const std::string& reason, std::uint64_t n = 1);
  void latency_s(double seconds);
  // Sets the service's level and message (sticky until changed).
  void status(int level, std::string message);

  // Totals since start; latency percentiles over the period since the previous call (which this
  // call closes).
  HealthSnapshot snapshot_and_reset_period();
  // Totals only (does not close the latency period).
  HealthSnapshot totals() const;

 private:
  mutable std::mutex mutex_;
  HealthSnapshot totals_;
  std::vector<double> period_latency_ms_;  // bounded reservoir
  std::uint64_t period_latency_seen_ = 0;
  std::uint64_t rng_ = 0x9E3779B97F4A7C15ull;
};

// Percentile of a sample (nearest rank, q in [0, 1]); 0 for an empty sample. Sorts `v`.
double percentile(std::vector<double>& v, double q);

}  // namespace flydar
