#include "flydar/common/time.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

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

// Between window closes consecutive mapped stamps keep the device spacing exactly (up to the
// drift): the estimators downstream differentiate them.
TEST(ClockMapper, StampsKeepTheDeviceSpacingBetweenWindows) {
  std::mt19937_64 rng(11);
  std::exponential_distribution<double> jitter(1.0 / 0.002);
  ClockMapper mapper;
  const std::int64_t host0 = 1'800'000'000 * kNsPerSec;
  std::int64_t last_offset = 0;
  int changes = 0, windows = 0;
  double largest_change_s = 0;
  for (int i = 0; i < 30 * 400; ++i) {  // 30 s at 400 Hz
    const std::int64_t device_ns = 5 * kNsPerSec + static_cast<std::int64_t>(i) * 2'500'000;
    const std::int64_t arrival = host0 + static_cast<std::int64_t>(i) * 2'500'000 +
                                 static_cast<std::int64_t>((0.0003 + jitter(rng)) * 1e9);
    const std::int64_t offset = mapper.update(device_ns, arrival) - device_ns;
    if (i % 200 == 0) ++windows;  // 0.5 s windows
    if (i > 400 && std::llabs(offset - last_offset) > 1000) {  // more than the drift's ns per sample
      ++changes;
      largest_change_s = std::max(largest_change_s, std::abs(static_cast<double>(offset - last_offset)) * 1e-9);
    }
    last_offset = offset;
  }
  EXPECT_LE(changes, windows) << "the mapping moved between window closes";
  EXPECT_LT(largest_change_s, 0.0005);
}

// A sender that stalls (an overloaded host, a USB hiccup) delivers seconds of samples late in one
// burst: whole windows are delayed. The mapping must stay on the undelayed envelope.
TEST(ClockMapper, AStalledSenderDoesNotTiltTheMapping) {
  ClockMapper mapper;
  const std::int64_t host0 = 1'800'000'000 * kNsPerSec;
  double worst_s = 0;
  std::int64_t released_until = 0;  // host time the stalled sender catches up
  for (int i = 0; i < 60 * 200; ++i) {  // 60 s at 200 Hz
    const std::int64_t t = static_cast<std::int64_t>(i) * 5 * kNsPerMs;
    std::int64_t arrival = host0 + t + 300 * kNsPerUs + (i % 7) * 100 * kNsPerUs;
    // stalls of 3 s at 20 s and 1.5 s at 40 s: everything queued meanwhile arrives at the end
    if (t >= 20 * kNsPerSec && t < 23 * kNsPerSec) released_until = host0 + 23 * kNsPerSec;
    if (t >= 40 * kNsPerSec && t < 41500 * kNsPerMs) released_until = host0 + 41500 * kNsPerMs;
    arrival = std::max(arrival, released_until);
    const std::int64_t mapped = mapper.update(10 * kNsPerSec + t, arrival);
    if (t > 2 * kNsPerSec) worst_s = std::max(worst_s, std::abs(static_cast<double>(mapped - (host0 + t))) * 1e-9);
  }
  EXPECT_LT(worst_s, 0.001) << "mapped time strayed " << worst_s << " s from the truth";
  EXPECT_LT(std::abs(mapper.stats().drift_ppm), 50.0);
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

// An arrival less delayed than every window minimum so far (the lower envelope improved) must
// not become a one-sample dip (that stamp early by the gap, the next one back on the old line):
// the line drops onto it and the next stamp follows one device period later.
TEST(ClockMapper, AnArrivalBelowTheLineLowersItInsteadOfDippingOneStamp) {
  ClockMapper mapper;
  const std::int64_t host0 = 1'800'000'000 * kNsPerSec;
  const std::int64_t period = 5 * kNsPerMs;
  std::vector<std::int64_t> spacing;  // mapped[i] - mapped[i - 1]
  std::int64_t prev = 0;
  for (int i = 0; i < 10 * 200; ++i) {  // 10 s at 200 Hz, latency 300-900 us
    const std::int64_t t = static_cast<std::int64_t>(i) * period;
    std::int64_t latency = 300 * kNsPerUs + (i % 7) * 100 * kNsPerUs;
    if (i == 1503) latency = 180 * kNsPerUs;  // one early arrival, mid-window
    const std::int64_t arrival = host0 + t + latency;
    const std::int64_t mapped = mapper.update(10 * kNsPerSec + t, arrival);
    EXPECT_LE(mapped, arrival);
    if (i == 1503) {
      EXPECT_EQ(mapped, arrival);
    }
    spacing.push_back(i ? mapped - prev : period);
    prev = mapped;
  }
  EXPECT_NEAR(static_cast<double>(spacing[1504]), static_cast<double>(period), 1000.0)
      << "the stamp after the early arrival went back to the old line";
  int dips = 0;
  for (std::size_t i = 400; i + 1 < spacing.size(); ++i)
    if (spacing[i] < period - 10 * kNsPerUs && spacing[i + 1] > period + 10 * kNsPerUs) ++dips;
  EXPECT_EQ(dips, 0);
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
