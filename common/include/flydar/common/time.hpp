#pragma once
// Host time and the device-to-host clock mapper.
//
// Flydar stamps every sample on one host clock: UTC nanoseconds obtained from CLOCK_MONOTONIC plus
// the UTC offset read once at process start. It therefore never steps backwards inside a process,
// even when the wall clock is set, and agrees across processes of one host to within microseconds.
// Cores never read a clock: they are handed times (int64 ns) by their node or by a replay.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

namespace flydar {

constexpr std::int64_t kNsPerSec = 1'000'000'000;
constexpr std::int64_t kNsPerUs = 1'000;
constexpr std::int64_t kNsPerMs = 1'000'000;

inline double ns_to_s(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
inline std::int64_t s_to_ns(double s) { return static_cast<std::int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5)); }

// Host clock: UTC ns, monotonic within the process.
std::int64_t host_now_ns();
// Raw CLOCK_MONOTONIC ns (for durations).
std::int64_t monotonic_now_ns();
// "2026-12-14T20:38:04.123Z"
std::string format_utc(std::int64_t utc_ns);

// Maps a device clock (e.g. PX4 time_usec) to host time from (device time, arrival time) pairs.
//
// Model: arrival = device * (1 + drift) + offset + delay, where delay >= 0 is transport latency
// and jitter. The least-delayed arrivals form a lower envelope of (arrival - device); the mapper
// keeps the minimum of each `bucket_s` window over the last `window_buckets` windows and fits the
// line under those minima closest to them (offset and drift), so queueing delays, bursts and whole
// windows delayed by a stalled sender do not leak into
// the mapping; the line moves only when a window closes, so consecutive stamps keep the device's
// spacing. Before two windows exist it uses the running minimum offset alone. A mapped time
// is never later than the arrival it came with. A device clock that jumps backwards (or forwards
// by more than `reset_jump_s`) restarts the fit and is counted.
class ClockMapper {
 public:
  struct Config {
    double bucket_s = 0.5;          // width of one lower-envelope window, s
    int window_buckets = 40;        // windows kept for the drift fit (20 s by default)
    double reset_jump_s = 5.0;      // device-time discontinuity that restarts the mapping, s
    double min_latency_s = 0.0;     // known minimum transport latency subtracted from arrivals, s
    double max_drift_ppm = 1000.0;  // larger drifts are not believed (crystals: tens of ppm)
  };
  struct Stats {
    std::uint64_t samples = 0;
    std::uint64_t resets = 0;       // device clock discontinuities
    std::uint64_t clamped = 0;      // mapped times clamped to their arrival time
    double drift_ppm = 0.0;         // current drift estimate
  };

  ClockMapper() : ClockMapper(Config{}) {}
  explicit ClockMapper(const Config& config);

  // Feeds one pair and returns the host time of the device instant `device_ns`.
  std::int64_t update(std::int64_t device_ns, std::int64_t arrival_host_ns);
  // Maps a device time with the current estimate (no update). Requires one update first.
  std::int64_t map(std::int64_t device_ns) const;
  bool initialised() const { return have_origin_; }
  const Stats& stats() const { return stats_; }
  void reset();

 private:
  struct Point {
    double device_s;  // device time relative to origin
    double offset_s;  // arrival - device, relative to origin offset
  };
  void refit();

  Config config_;
  Stats stats_;
  bool have_origin_ = false;
  std::int64_t origin_device_ns_ = 0;
  std::int64_t origin_host_ns_ = 0;
  std::int64_t last_device_ns_ = 0;
  std::deque<Point> minima_;   // one per finished bucket
  std::optional<Point> current_;  // minimum of the open bucket
  double bucket_start_s_ = 0.0;
  double intercept_s_ = 0.0;   // offset at device_s = 0
  double slope_ = 0.0;         // drift (dimensionless)
};

}  // namespace flydar
