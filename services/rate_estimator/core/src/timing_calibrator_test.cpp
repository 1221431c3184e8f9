#include "flydar/rate_estimator/timing_calibrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "flydar/common/frames.hpp"

using namespace flydar;
using flydar::rate::TimingCalibrator;

namespace {
// An undistorted magnetometer: the reading (cos psi, -sin psi) is on the unit circle, phase psi.
const TimingCalibrator::UnitOf kIdentity{};

// Rate steps 3 -> 5 Hz (first order, tau 0.4 s); gyro at 200 Hz (mean over each interval, with a
// bias); magnetometer phase at the true instant, the model believing it `error_s` later. From
// sample `switch_at` on the model corrects its instants by `correction_s` (ages that much longer,
// reported as a shift of its instants) and is left `error_s - correction_s` off.
void feed(TimingCalibrator& cal, double error_s, double gyro_bias, double phase_noise, int seed, int samples = 8000,
          int switch_at = -1, double correction_s = 0) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::normal_distribution<double> n(0, 1);
  const double dt = 0.005;
  double w = hz_to_rad_s(3), psi = 0;
  std::vector<double> psi_hist, w_hist;
  for (int k = 0; k < samples; ++k) {
    const double t = k * dt;
    const double cmd = hz_to_rad_s(3.0 + std::floor(t / 8.0) * 0.5);
    // integrate finely over the interval, remembering the mean rate
    double mean = 0;
    for (int j = 0; j < 10; ++j) {
      psi += w * dt / 10;
      mean += w / 10;
      w += (cmd - w) * (dt / 10) / 0.4;
    }
    psi_hist.push_back(psi);
    w_hist.push_back(w);
    cal.on_gyro(t, dt, mean - gyro_bias + 0.002 * n(rng), true, kIdentity);
    if (k % 2 == 0 && k > 2) {
      const bool later = switch_at >= 0 && k >= switch_at;
      const double shift = later && k - 2 < switch_at ? -correction_s : 0.0;
      const double model_age = 0.0025 + (later ? correction_s : 0.0);
      const double age_true = 0.0025 + error_s;
      // psi at t - age_true (interpolate within the last interval)
      const double f = age_true / dt;
      const double p = psi_hist[psi_hist.size() - 1] - f * (psi_hist[psi_hist.size() - 1] - psi_hist[psi_hist.size() - 2]);
      const double ph = p + phase_noise * n(rng);
      cal.on_mag(t, model_age, std::cos(ph), -std::sin(ph), w, 0.0, shift, kIdentity);
    }
  }
  cal.on_gyro(samples * dt, dt, 0, false, kIdentity);  // the run ends
}

double run(double error_s, double gyro_bias, double phase_noise, int seed) {
  TimingCalibrator cal;
  feed(cal, error_s, gyro_bias, phase_noise, seed);
  return cal.offset_s();
}
}  // namespace

TEST(TimingCalibrator, MeasuresTheMagnetometerOffsetAgainstTheGyro) {
  EXPECT_NEAR(run(1.2e-3, 0.0, 0.005, 1), 1.2e-3, 0.1e-3);
  EXPECT_NEAR(run(-0.7e-3, 0.01, 0.005, 2), -0.7e-3, 0.1e-3);  // a gyro bias is a drift, not an offset
}

TEST(TimingCalibrator, AtOneRateItLearnsNothing) {
  TimingCalibrator cal;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 0.005;
    cal.on_gyro(t, 0.005, 30.0, true, kIdentity);
    const double ph = 30.0 * (t - 0.004);
    if (k % 2 == 0) cal.on_mag(t, 0.0025, std::cos(ph), -std::sin(ph), 30.0, 0.0, 0.0, kIdentity);
  }
  cal.on_gyro(20.0, 0.005, 0, false, kIdentity);
  EXPECT_EQ(cal.runs_used(), 0u);
  EXPECT_EQ(cal.offset_s(), 0.0);
  EXPECT_EQ(cal.variance_s2(1e-6), 1e-6);
}

TEST(TimingCalibrator, APriorShrinksAWeakRunAndNotAStrongOne) {
  const double prior = 1e-6;  // (1 ms)^2
  TimingCalibrator strong, weak;
  feed(strong, 1.2e-3, 0.0, 0.005, 3);
  feed(weak, 1.2e-3, 0.0, 0.3, 3, 2000);  // noisy and short: 8 s, one rate step
  ASSERT_GE(strong.runs_used(), 1u);
  ASSERT_EQ(weak.runs_used(), 1u);
  EXPECT_NEAR(strong.offset_s(prior), strong.offset_s(), 0.02 * std::abs(strong.offset_s()));
  // Posterior mean = likelihood estimate * (1 - posterior variance / prior variance).
  const double v = weak.variance_s2(prior);
  EXPECT_GT(v, 0.1 * prior);
  EXPECT_NEAR(weak.offset_s(prior), weak.offset_s() * (1.0 - v / prior), 1e-9);
  EXPECT_LT(std::abs(weak.offset_s(prior)), 0.9 * std::abs(weak.offset_s()));
}

TEST(TimingCalibrator, FollowsTheSampleInstantModelWhenItMoves) {
  // The model's instants are 3 ms off, then it moves them by 1.8 ms: the run in progress restarts
  // (its samples mix both), the runs already closed are carried over by the shift; 1.2 ms remain.
  TimingCalibrator cal;
  feed(cal, 3.0e-3, 0.0, 0.005, 4, 8000, 4000, 1.8e-3);
  EXPECT_GE(cal.runs_used(), 2u);
  EXPECT_NEAR(cal.offset_s(), 1.2e-3, 0.1e-3);
}
