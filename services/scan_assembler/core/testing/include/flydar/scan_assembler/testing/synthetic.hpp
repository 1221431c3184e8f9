#pragma once
// Test support: synthetic spin profiles with exact headings, and the rate ticks and laser blocks
// an ideal estimator and laser would produce from them. Header-only; tests and benchmarks only.
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/scan_assembler/types.hpp"

namespace flydar::scan::testing {

// Heading psi(t) = psi0 + w0 t + a t^2 / 2 (t in s from t0_ns), rate w0 + a t.
struct SpinProfile {
  std::int64_t t0_ns = 1'700'000'000LL * kNsPerSec;
  double psi0_rad = 0.3;
  double rate0_rad_s = hz_to_rad_s(6.0);
  double accel_rad_s2 = 0.0;
  double t(std::int64_t t_ns) const { return ns_to_s(t_ns - t0_ns); }
  double heading(std::int64_t t_ns) const {  // unwrapped
    const double s = t(t_ns);
    return psi0_rad + rate0_rad_s * s + 0.5 * accel_rad_s2 * s * s;
  }
  double rate(std::int64_t t_ns) const { return rate0_rad_s + accel_rad_s2 * t(t_ns); }
};

// One tick every 1 / tick_hz from t0 for duration_s.
inline std::vector<RateSample> rate_ticks(const SpinProfile& p, double duration_s, double tick_hz = 500.0) {
  std::vector<RateSample> out;
  const auto n = static_cast<std::size_t>(duration_s * tick_hz);
  for (std::size_t k = 0; k <= n; ++k) {
    RateSample r;
    r.t_ns = p.t0_ns + s_to_ns(static_cast<double>(k) / tick_hz);
    r.seq = static_cast<std::uint32_t>(k);
    r.rate_rad_s = p.rate(r.t_ns);
    r.heading_rad = wrap_2pi(p.heading(r.t_ns));
    out.push_back(r);
  }
  return out;
}

// Laser blocks of `block` samples at `rate_hz` from t0 + start_s, ranges from range_of(index).
struct LaserBlocks {
  std::vector<std::int64_t> first_ns;
  std::vector<std::vector<float>> ranges;
  std::vector<std::vector<std::uint8_t>> quality;
  double period_s = 0.0;
  LaserBlock block(std::size_t i) const {
    LaserBlock b;
    b.first_ns = first_ns[i];
    b.first_index = 0;
    b.sample_period_s = period_s;
    b.ranges_m = ranges[i];
    b.quality = quality[i];
    return b;
  }
  std::size_t size() const { return first_ns.size(); }
  std::int64_t sample_ns(std::size_t block_index, std::size_t k) const {
    return first_ns[block_index] + static_cast<std::int64_t>(std::llround(static_cast<double>(k) * period_s * 1e9));
  }
};

inline LaserBlocks laser_blocks(const SpinProfile& p, double duration_s, double rate_hz = 16000.0,
                                std::size_t block = 400, double start_s = 0.0,
                                const std::function<float(std::uint64_t)>& range_of = {}) {
  LaserBlocks out;
  out.period_s = 1.0 / rate_hz;
  const auto n = static_cast<std::uint64_t>(duration_s * rate_hz);
  for (std::uint64_t i = 0; i < n; i += block) {
    const std::int64_t first = p.t0_ns + s_to_ns(start_s + static_cast<double>(i) / rate_hz);
    out.first_ns.push_back(first);
    std::vector<float> r;
    std::vector<std::uint8_t> q;
    for (std::uint64_t k = i; k < std::min<std::uint64_t>(n, i + block); ++k) {
      const float range = range_of ? range_of(k) : 2.0f + 0.001f * static_cast<float>(k % 1000);
      r.push_back(range);
      q.push_back(range > 0.0f ? 100 : 0);
    }
    out.ranges.push_back(std::move(r));
    out.quality.push_back(std::move(q));
  }
  return out;
}

}  // namespace flydar::scan::testing
