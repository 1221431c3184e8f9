#include "flydar/common/time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using flydar::ClockMapper;
using flydar::kNsPerMs;
using flydar::kNsPerSec;
using flydar::kNsPerUs;

TEST(HostClock, IsMonotonicAndNearUtc) {
  const auto a = flydar::host_now_ns();
  const auto b = flydar::host_now_ns();
  EXPECT_GE(b, a);
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  const std::int64_t utc = ts.tv_sec * kNsPerSec + ts.tv_nsec;
  EXPECT_LT(std::llabs(utc - b), 50 * kNsPerMs);
}

TEST(HostClock, FormatsUtc) { EXPECT_EQ(flydar::format_utc(1'700'000'000'123'000'000), "2023-11-14T22:13:20.123Z"); }

// Device clock with drift and an offset, arrivals delayed by a minimum latency plus exponential
// jitter and occasional bursts: the mapped times must follow the true measurement instants far
// better than the arrival stamps do.
TEST(ClockMapper, RecoversOffsetAndDriftUnderJitter) {
  std::mt19937_64 rng(7);
  std::exponential_distribution<double> jitter(1.0 / 0.002);  // mean 2 ms
  std::uniform_real_distribution<double> u(0, 1);
  const double drift = 80e-6;  // device runs 80 ppm slow relative to host
  const std::int64_t host0 = 1'800'000'000 * kNsPerSec;
  ClockMapper mapper;
  double worst_after_settle = 0, sum_sq = 0, arrival_sum_sq = 0;
  int n = 0;
  for (int i = 0; i < 60 * 200; ++i) {  // 60 s at 200 Hz
    const double t = i * 0.005;          // true host time of measurement, s from host0
    const std::int64_t device_ns = static_cast<std::int64_t>((t * (1.0 - drift) + 12.345) * 1e9);
    double delay = 0.0005 + jitter(rng);
    if (u(rng) < 0.01) delay += 0.05;  // a burst (USB/radio hiccup)
    const std::int64_t true_host = host0 + static_cast<std::int64_t>(t * 1e9);
    const std::int64_t arrival = true_host + static_cast<std::int64_t>(delay * 1e9);
    const std::int64_t mapped = mapper.update(device_ns, arrival);
    if (t > 5.0) {
      const double err = static_cast<double>(mapped - true_host) * 1e-9;
      worst_after_settle = std::max(worst_after_settle, std::abs(err));
      sum_sq += err * err;
      arrival_sum_sq += delay * delay;
      ++n;
    }
  }
  const double rms = std::sqrt(sum_sq / n);
  const double arrival_rms = std::sqrt(arrival_sum_sq / n);
  EXPECT_LT(rms, 0.0008) << "mapped RMS error " << rms;  // within the 0.5 ms minimum latency + a little
  EXPECT_LT(worst_after_settle, 0.002);
  EXPECT_LT(rms, arrival_rms / 3) << "mapping should beat arrival stamping";
  // offset (arrival - device) grows by drift / (1 - drift) per device second
  EXPECT_NEAR(mapper.stats().drift_ppm, 80.0, 5.0);
}

TEST(ClockMapper, NeverMapsLaterThanArrival) {
  ClockMapper mapper;
  std::int64_t host = 1'000 * kNsPerSec;
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t dev = i * 5 * kNsPerMs;
    host += 5 * kNsPerMs + (i % 7) * kNsPerUs * 100;
    EXPECT_LE(mapper.update(dev, host), host);
  }
}

TEST(ClockMapper, DeviceClockGoingBackwardsRestarts) {
  ClockMapper mapper;
  const std::int64_t host0 = 100 * kNsPerSec;
  for (int i = 0; i < 100; ++i) mapper.update(50 * kNsPerSec + i * 10 * kNsPerMs, host0 + i * 10 * kNsPerMs);
  EXPECT_EQ(mapper.stats().resets, 0u);
  // Device reboots: its clock restarts near zero.
  const std::int64_t host1 = host0 + 2 * kNsPerSec;
  const std::int64_t mapped = mapper.update(1 * kNsPerMs, host1);
  EXPECT_EQ(mapper.stats().resets, 1u);
  EXPECT_EQ(mapped, host1);
  EXPECT_EQ(mapper.update(11 * kNsPerMs, host1 + 10 * kNsPerMs), host1 + 10 * kNsPerMs);
}
