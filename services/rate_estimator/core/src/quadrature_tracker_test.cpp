#include "flydar/rate_estimator/quadrature_tracker.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "run_helpers.hpp"

using namespace flydar;
using namespace flydar::rate;
using namespace flydar::rate::testing;

namespace {
std::uint64_t event(const Estimator& e, const char* name) {
  auto it = e.events().find(name);
  return it == e.events().end() ? 0 : it->second;
}
std::uint64_t rejection(const Estimator& e, const char* name) {
  auto it = e.rejections().find(name);
  return it == e.rejections().end() ? 0 : it->second;
}
}  // namespace

TEST(QuadratureTracker, LocksFromNothingOnAConstantSaturatedSpin) {
  SyntheticConfig c;
  c.command = {{0.0, 8.0}};  // beyond the gyro's range from the first sample: no gyro help at all
  c.duration_s = 20;
  c.hard_x_g = 0.06;
  c.hard_y_g = -0.04;
  const auto run = generate(c);
  QuadratureTracker est;
  const auto r = run_estimator(est, run, 200, 5.0);
  EXPECT_GE(r.first_tracking_s, 0.0);
  EXPECT_LT(r.first_tracking_s, 3.0);
  EXPECT_EQ(r.tracking_fraction, 1.0);
  EXPECT_LT(r.rms_rate_hz, 0.01);
  EXPECT_LT(r.rms_heading_deg, 2.0);
  EXPECT_EQ(event(est, "lock_lost"), 0u);
}

TEST(QuadratureTracker, TracksAStaircaseThroughSaturation) {
  auto c = staircase();
  c.hard_x_g = 0.05;
  c.soft_xx = 1.05;
  c.soft_xy = 0.03;
  c.soft_yy = 0.96;
  const auto run = generate(c);
  QuadratureTracker est;
  const auto r = run_estimator(est, run, 200, 2.0);
  EXPECT_EQ(r.tracking_fraction, 1.0);
  EXPECT_LT(r.rms_rate_hz, 0.005);   // including every step
  EXPECT_LT(r.max_rate_hz, 0.1);
  EXPECT_LT(r.rms_heading_deg, 2.0);
  EXPECT_GT(est.centripetal().radius_m(), 0.025);  // learnt the IMU's 3.2 cm offset from the spin axis
  EXPECT_LT(est.centripetal().radius_m(), 0.038);
}

TEST(QuadratureTracker, WithoutTheAccelerometerItStillTracksOnTheMagnetometerAlone) {
  const auto run = generate(staircase());
  QuadratureTrackerConfig cfg;
  cfg.use_centripetal = false;
  QuadratureTracker est(cfg);
  const auto r = run_estimator(est, run, 200, 2.0);
  EXPECT_EQ(r.tracking_fraction, 1.0);
  EXPECT_LT(r.rms_rate_hz, 0.05);
}

TEST(QuadratureTracker, DetectsAnInvertingGyroAndIgnoresIt) {
  auto c = staircase();
  c.gyro_wraps = true;  // beyond range the reading flips sign (and nothing says it clipped)
  const auto run = generate(c);
  QuadratureTracker est;
  const auto r = run_estimator(est, run, 200, 2.0);
  EXPECT_GT(event(est, "gyro_inverted"), 100u);
  EXPECT_EQ(r.tracking_fraction, 1.0);
  EXPECT_LT(r.rms_rate_hz, 0.01);
}

TEST(QuadratureTracker, RelocksAfterImuAndMagnetometerGaps) {
  SyntheticConfig c;
  c.command = {{0.0, 4.0}, {6.0, 7.5}};
  c.duration_s = 30;
  c.imu_gaps = {{12.0, 13.5}};
  c.mag_gaps = {{20.0, 21.6}};
  const auto run = generate(c);
  QuadratureTracker est;
  const auto r = run_estimator(est, run);
  EXPECT_GE(event(est, "imu_gap"), 1u);
  EXPECT_GE(event(est, "mag_gap"), 1u);
  EXPECT_GE(event(est, "acquired"), 3u);
  // Lost during the gaps, tracking again within two seconds of each.
  bool lost_in_imu_gap = false, lost_in_mag_gap = false;
  for (const auto& o : r.ticks) {
    const double t = ns_to_s(o.t_ns);
    if (t > 13.0 && t < 13.5) lost_in_imu_gap |= o.state == State::Lost;
    if (t > 21.0 && t < 21.6) lost_in_mag_gap |= o.state == State::Lost;
    if ((t > 15.5 && t < 20.0) || t > 23.6) {
      ASSERT_EQ(o.state, State::Tracking) << "at " << t;
      ASSERT_NEAR(rad_s_to_hz(o.rate_rad_s), rad_s_to_hz(run.truth.rate_at(t)), 0.05) << "at " << t;
    }
  }
  EXPECT_TRUE(lost_in_imu_gap);
  EXPECT_TRUE(lost_in_mag_gap);
}

TEST(QuadratureTracker, SurvivesBadInputWithCounters) {
  SyntheticConfig c;
  c.command = {{0.0, 7.0}};
  c.duration_s = 20;
  const auto run = generate(c);
  QuadratureTracker est;
  int k = 0;
  const auto r = run_estimator(est, run, 200, 5.0, 1e9, [&](ImuInput& s) {
    ++k;
    if (k % 500 == 0) s.gyro_z_rad_s = std::numeric_limits<double>::quiet_NaN();
    if (k % 700 == 0 && s.mag_fresh) s.mag_y = std::numeric_limits<double>::infinity();
    if (k % 900 == 0) s.t_ns -= 6'000'000;  // 6 ms back: before the previous sample
  });
  EXPECT_GT(rejection(est, "non_finite"), 5u);
  EXPECT_GT(rejection(est, "out_of_order"), 3u);
  EXPECT_GT(rejection(est, "mag_non_finite"), 0u);
  EXPECT_EQ(r.tracking_fraction, 1.0);
  EXPECT_LT(r.rms_rate_hz, 0.01);
}

TEST(QuadratureTracker, AStuckMagnetometerIsRejectedAndLosesLock) {
  SyntheticConfig c;
  c.command = {{0.0, 7.0}};
  c.duration_s = 20;
  const auto run = generate(c);
  QuadratureTracker est;
  double stuck[3] = {0, 0, 0};
  const auto r = run_estimator(est, run, 200, 0, 1e9, [&](ImuInput& s) {
    const double t = ns_to_s(s.t_ns);
    if (t < 10.0) {
      stuck[0] = s.mag_x;
      stuck[1] = s.mag_y;
      stuck[2] = s.mag_z;
    } else {
      s.mag_x = stuck[0];  // still flagged fresh, the values frozen
      s.mag_y = stuck[1];
      s.mag_z = stuck[2];
    }
  });
  EXPECT_GT(rejection(est, "mag_repeated"), 500u);
  EXPECT_EQ(r.ticks.back().state, State::Lost);
  EXPECT_GE(event(est, "mag_gap"), 1u);
}

TEST(QuadratureTracker, TimeGoingFarBackRestarts) {
  SyntheticConfig c;
  c.command = {{0.0, 6.5}};
  c.duration_s = 12;
  auto run = generate(c);
  // Replay the run a second time on the same clock (an autopilot reboot): time jumps back 12 s.
  auto again = run.samples;
  run.samples.insert(run.samples.end(), again.begin(), again.end());
  QuadratureTracker est;
  TickDriver d(est, 200);
  std::vector<RateOutput> out;
  for (const auto& s : run.samples) d.add(s, [&](const RateOutput& o) { out.push_back(o); });
  EXPECT_EQ(est.events().at("time_reset"), 1u);
  EXPECT_EQ(out.back().state, State::Tracking);
  EXPECT_NEAR(rad_s_to_hz(out.back().rate_rad_s), 6.5, 0.02);
}

TEST(QuadratureTracker, ReportsVariancesThatCoverItsErrors) {
  SyntheticConfig c;
  c.command = {{0.0, 7.0}};
  c.duration_s = 20;
  const auto run = generate(c);
  QuadratureTracker est;
  const auto r = run_estimator(est, run, 200, 5.0);
  int inside = 0, n = 0;
  for (const auto& o : r.ticks) {
    const double t = ns_to_s(o.t_ns);
    if (t < 5.0) continue;
    const double e = o.rate_rad_s - run.truth.rate_at(t);
    inside += std::abs(e) < 3.0 * std::sqrt(o.rate_variance);
    ++n;
  }
  EXPECT_GT(static_cast<double>(inside) / n, 0.9);
}

// A spin-up from rest to 8 Hz on PX4-like commensurate clocks (200 Hz IMU, 100 Hz magnetometer):
// magnetometer samples measured 1 ms after an IMU instant and delivered 0.5 ms later, i.e. 4 ms old
// where the model's centre of the IMU period says 2.5 ms (1.5 ms for the calibration to learn).
SyntheticConfig spin_up_with_late_magnetometer() {
  SyntheticConfig c;
  c.imu_hz = 200;
  c.mag_hz = 100;
  c.mag_clock_ppm = 0;
  c.mag_phase_s = 0.001;
  c.mag_latency_s = 0.0005;
  c.initial_rate_hz = 0;
  c.tau_s = 0.6;
  c.command = {{0.0, 0.0}, {1.0, 8.0}};
  c.duration_s = 25;
  return c;
}

TEST(QuadratureTracker, LearnsTheMagnetometerOffsetFromTheSpinUpBeforeItLocks) {
  // PX4-like commensurate clocks (200 Hz IMU, 100 Hz magnetometer): the fresh flags place the
  // samples only within the 5 ms IMU period. Here they are 4 ms old when delivered (measured 1 ms
  // after an IMU instant, 0.5 ms latency), the model's centre says 2.5 ms: 1.5 ms unknown, 4.3 deg
  // at 8 Hz. The gyro is trusted only during the spin-up (below 5.56 Hz), before lock.
  const auto run = generate(spin_up_with_late_magnetometer());
  QuadratureTracker est;
  const auto r = run_estimator(est, run, 200, 6.0);  // saturated from about 2 s on
  EXPECT_EQ(r.tracking_fraction, 1.0);
  EXPECT_GE(est.timing_calibration().runs_used(), 1u);
  EXPECT_NEAR(est.timing_calibration().offset_s(2e-6), 0.0015, 0.0003);
  EXPECT_LT(r.rms_heading_deg, 1.0);
}

TEST(QuadratureTracker, TheMotorsFieldDuringTheSpinUpDoesNotPassForATimingOffset) {
  // As above, plus the motor current's field growing with the throttle (~ rate^2, 0.025 G at full
  // throttle, the simulator's value): the iron fit of the spinning phase averages over it, so during
  // the slow start of the spin-up the phase carries an error that depends on the heading and the
  // rate. Fitted beside the offset, it does not bias it; without that term, for this heading, it does.
  SyntheticConfig c = spin_up_with_late_magnetometer();
  c.motor_x_g = 0.02;
  c.motor_y_g = -0.015;
  auto error_ms = [&](bool motor_term, double heading) {
    c.initial_heading_rad = heading;
    QuadratureTrackerConfig q;
    q.timing_calibration.motor_field = motor_term;
    QuadratureTracker est(q);
    run_estimator(est, generate(c), 200, 6.0);
    return (est.timing_calibration().offset_s(2e-6) - 0.0015) * 1e3;
  };
  double worst_with = 0, worst_without = 0;
  for (double h : {0.0, 1.6, 3.1, 4.7}) {
    worst_with = std::max(worst_with, std::abs(error_ms(true, h)));
    worst_without = std::max(worst_without, std::abs(error_ms(false, h)));
  }
  EXPECT_LT(worst_with, 0.3);  // ms (0.2 measured; 0.7 without the term)
  EXPECT_GT(worst_without, 2.0 * worst_with);
}
