#include "flydar/rate_estimator/mag_timing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using flydar::rate::MagTiming;

namespace {

struct TimingResult {
  double rms_error_s = 0;     // of the age estimate, after warm-up
  double mean_sigma_s = 0;    // the estimator's own claim
  double locked_fraction = 0;
  std::uint64_t restarts = 0;
  double period_s = 0;
  int outside = 0;            // estimates whose claimed range (centre +- sqrt(3) sigma) missed the truth
};

// Magnetometer instants on a grid (rate mag_hz, clock error ppm, phase), IMU messages at imu_hz
// with optional uniform jitter; the latest magnetometer sample is "fresh" in the first message
// at or after it.
TimingResult simulate(double imu_hz, double mag_hz, double ppm, double jitter_s, double duration_s = 20.0,
                      double warmup_s = 5.0, double allowance_s = 0.0) {
  flydar::rate::MagTimingConfig config;
  config.jitter_s = allowance_s;
  MagTiming timing(config);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-1, 1);
  const double mag_period = 1.0 / (mag_hz * (1 + ppm * 1e-6));
  double next_mag = 0.0017, last_mag = -1;
  bool pending = false;
  TimingResult r;
  double se = 0, ss = 0;
  int n = 0, locked = 0, fresh = 0;
  for (int k = 1; k * (1.0 / imu_hz) < duration_s; ++k) {
    const double t = k / imu_hz + jitter_s * uni(rng);
    while (next_mag <= t) {
      last_mag = next_mag;
      pending = true;
      next_mag += mag_period;
    }
    const auto e = timing.update(t, pending);
    if (pending) {
      ++fresh;
      if (t > warmup_s) {
        const double err = e.age_s - (t - last_mag);
        if (std::abs(err) > std::sqrt(3.0 * e.var_s2) + 1e-6) ++r.outside;
        se += err * err;
        ss += std::sqrt(e.var_s2);
        ++n;
        locked += e.from_grid;
      }
    }
    pending = false;
  }
  r.rms_error_s = std::sqrt(se / n);
  r.mean_sigma_s = ss / n;
  r.locked_fraction = static_cast<double>(locked) / n;
  r.restarts = timing.restarts();
  r.period_s = timing.period_s();
  return r;
}

}  // namespace

TEST(MagTiming, LearnsTheGridOfASlowerMagnetometer) {
  // 100 Hz magnetometer, 250 Hz IMU, 150 ppm apart: each interval is 4 ms long (1.15 ms sigma
  // if treated as uniform); the grid pins the instant far tighter once the clocks have slid past
  // each other by the 2 ms pattern (13 s at 150 ppm).
  const auto early = simulate(250, 100, 150, 0.0, 26.0, 1.0);
  EXPECT_GT(early.locked_fraction, 0.97);
  EXPECT_EQ(early.outside, 0);  // the feasible set always contains the truth
  const auto r = simulate(250, 100, 150, 0.0, 40.0, 26.0);
  EXPECT_EQ(r.locked_fraction, 1.0);
  EXPECT_NEAR(r.period_s, 1.0 / (100 * 1.00015), 2e-9);
  EXPECT_LT(r.rms_error_s, 10e-6);
  EXPECT_EQ(r.outside, 0);
}

TEST(MagTiming, CommensurateRatesLeaveTheGcdAmbiguityAndSayIt) {
  // Exactly 100 and 250 Hz: the interval pattern repeats every 20 ms and leaves a 2 ms ambiguity.
  const auto r = simulate(250, 100, 0.0, 0.0);
  EXPECT_NEAR(r.mean_sigma_s, 2e-3 / std::sqrt(12.0), 0.1e-3);
  EXPECT_EQ(r.outside, 0);
}

TEST(MagTiming, JitteredMessagesStillBeatThePlainInterval) {
  // Jitter of +-0.3 ms on the message instants breaks the pattern quickly.
  const auto r = simulate(250, 100, 300, 0.3e-3, 20.0, 5.0, 0.3e-3);
  EXPECT_LT(r.rms_error_s, 0.3e-3);  // the plain interval: 1.15 ms
  EXPECT_EQ(r.outside, 0);
}

TEST(MagTiming, AJitterAllowanceKeepsTheTruthInsideAtTheCostOfWidth) {
  // Magnetometer instants that stray +-0.1 ms from their grid (PX4 work-queue scheduling).
  const auto r = simulate(250, 100, 150, 0.0, 40.0, 26.0, 0.1e-3);
  EXPECT_EQ(r.outside, 0);
  EXPECT_GE(r.mean_sigma_s, 0.2e-3 / std::sqrt(12.0) - 1e-6);  // never narrower than the allowance
  EXPECT_LT(r.mean_sigma_s, 0.15e-3);
  EXPECT_LT(r.rms_error_s, 0.1e-3);
}

TEST(MagTiming, FiftyHertzMessagesWithAHundredHertzMagnetometerFallBackToTheInterval) {
  // Every message is fresh: the grid cannot be numbered; the interval is all there is.
  const auto r = simulate(50, 100, 100, 0.0);
  EXPECT_EQ(r.locked_fraction, 0.0);
  EXPECT_NEAR(r.mean_sigma_s, 0.02 / std::sqrt(12.0), 1e-4);
}
