#include "flydar/rate_estimator/paper_ekf.hpp"

#include <gtest/gtest.h>

#include "run_helpers.hpp"

using namespace flydar;
using namespace flydar::rate;
using namespace flydar::rate::testing;

TEST(PaperEkf, FollowsTheGyroWhileItIsInRange) {
  SyntheticConfig c;
  c.command = {{0.0, 4.0}};
  c.duration_s = 20;
  c.gyro_bias_rad_s = 0.0;
  const auto run = generate(c);
  PaperEkf est;
  const auto r = run_estimator(est, run, 200, 8.0);
  EXPECT_EQ(r.tracking_fraction, 1.0);
  EXPECT_LT(r.rms_rate_hz, 0.02);
}

TEST(PaperEkf, RecoversTheRateBeyondGyroSaturationWithTheConsistentSign) {
  // Spin-up through the 5.56 Hz limit to 8 Hz: the bias state must carry the difference
  // w_h - w_gyro (eq. 8), so the estimate is u + x1 = 8 Hz; the misprinted eq. 18 (u - x1)
  // would give 5.56 - 2.44 = 3.1 Hz.
  SyntheticConfig c;
  c.command = {{0.0, 4.0}, {5.0, 8.0}};
  c.duration_s = 25;
  const auto run = generate(c);
  PaperEkf est;
  const auto r = run_estimator(est, run, 200, 15.0);
  EXPECT_LT(r.rms_rate_hz, 0.05);
  EXPECT_GT(est.state(0), hz_to_rad_s(2.0));  // the bias state holds the missing ~2.4 Hz
  EXPECT_TRUE(r.ticks.back().gyro_saturated);
}

TEST(PaperEkf, HardIronAtRestDoesNotDisturbTheSpinUp) {
  // Started at rest with a hard-iron offset, spun up to 3 Hz (gyro in range). The centre is the
  // mean over the last revolution; an exponential running mean started at rest kept the static
  // reading's offset into the spin, and the bias state rang at the spin frequency by +-0.4 Hz for
  // seconds (0.13 Hz RMS 2-5 s after the spin-up on the simulated rig).
  SyntheticConfig c;
  c.command = {{0.0, 0.0}, {2.0, 3.0}};
  c.initial_rate_hz = 0.0;
  c.duration_s = 8;
  c.hard_x_g = 0.08;
  c.hard_y_g = -0.05;
  c.gyro_bias_rad_s = 0.0;
  const auto run = generate(c);
  PaperEkf est;
  const auto r = run_estimator(est, run, 200, 4.0);
  EXPECT_EQ(r.tracking_fraction, 1.0);
  EXPECT_LT(r.rms_rate_hz, 0.02);
}

TEST(PaperEkf, PolarExtrapolationSurvivesItsSingularity) {
  // A magnetometer sample at theta = 90 deg (cos theta = 0, m_x = 0 exactly); eq. 19 as printed
  // (no centring of the magnetometer).
  PaperEkfConfig config;
  config.centre_magnetometer = false;
  PaperEkf est(config);
  ImuInput s;
  s.t_ns = 1'000'000'000;
  s.gyro_z_rad_s = 20.0;
  s.mag_x = 0.0;
  s.mag_y = -0.3;  // heading atan2(-m_y, m_x) = +90 deg
  s.mag_z = 0.3;
  s.mag_fresh = true;
  ASSERT_TRUE(est.add(s));
  // The first tick (the start) extrapolates with the gyro and the initial bias, 20 rad/s, 3 ms.
  est.tick(s.t_ns + 3'000'000);
  const double r = 0.3 / std::sqrt(0.18);
  EXPECT_NEAR(est.last_measurement(), r * std::cos(kPi / 2 + 20.0 * 0.003), 1e-9);
  // The second with the rate of the first, u + x1 = 20 rad/s, over 8 ms.
  const auto o = est.tick(s.t_ns + 8'000'000);
  EXPECT_NEAR(est.last_measurement(), r * std::cos(kPi / 2 + 20.0 * 0.008), 1e-9);
  EXPECT_TRUE(std::isfinite(o.rate_rad_s));
  EXPECT_TRUE(std::isfinite(o.heading_rad));
}

TEST(PaperEkf, GoesLostWithoutDataAndRestarts) {
  SyntheticConfig c;
  c.command = {{0.0, 4.5}};
  c.duration_s = 15;
  c.mag_gaps = {{6.0, 8.0}};
  const auto run = generate(c);
  PaperEkf est;
  const auto r = run_estimator(est, run, 200);
  bool lost = false;
  for (const auto& o : r.ticks) {
    const double t = ns_to_s(o.t_ns);
    if (t > 7.2 && t < 8.0) lost |= o.state == State::Lost;
  }
  EXPECT_TRUE(lost);
  EXPECT_EQ(r.ticks.back().state, State::Tracking);
}
