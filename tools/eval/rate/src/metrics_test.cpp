#include "flydar/eval_rate/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace flydar::eval;

namespace {
// A staircase truth: 3 Hz until 10 s, then 4 Hz (first-order, tau 0.2 s); heading integrated.
TruthSeries staircase_truth() {
  std::vector<double> t, r, h, c;
  double rate = 3.0, heading = 0.0;
  for (int i = 0; i <= 20000; ++i) {
    const double ti = i * 1e-3;
    const double cmd = ti < 10.0 ? 3.0 : 4.0;
    t.push_back(ti);
    r.push_back(rate);
    h.push_back(std::fmod(heading, 2 * M_PI));
    c.push_back(cmd);
    heading += 2 * M_PI * rate * 1e-3;
    rate += (cmd - rate) * 1e-3 / 0.2;
  }
  return TruthSeries(t, r, h, c);
}
}  // namespace

TEST(Metrics, KnownErrorsGiveKnownNumbers) {
  const TruthSeries truth = staircase_truth();
  EstimateSeries e;
  // Estimate = truth + 0.02 Hz, except just after the step (it holds 3 Hz from 10.01 to 10.5 s);
  // heading 2 degrees off; first tick untracked.
  for (int i = 0; i < 4000; ++i) {
    const double t = i * 0.005;
    const double rate = t >= 10.01 && t < 10.5 ? 3.0 : truth.rate_hz(t) + 0.02;
    e.t_s.push_back(t);
    e.rate_hz.push_back(rate);
    e.heading_rad.push_back(std::fmod(truth.heading_rad(t) + 2.0 * M_PI / 180.0, 2 * M_PI));
    e.tracking.push_back(i > 0);
    e.heading_valid.push_back(1);
  }
  const Metrics m = compute_metrics(e, truth);
  EXPECT_NEAR(m.first_lock_s, 0.005, 1e-9);
  EXPECT_NEAR(m.heading_rms_deg, 2.0, 1e-6);
  EXPECT_NEAR(m.heading_bias_deg, 2.0, 1e-6);
  EXPECT_NEAR(m.steady_bias_hz, 0.02, 1e-6);
  EXPECT_NEAR(m.steady_std_hz, 0.0, 1e-6);   // a constant offset is bias, not noise
  EXPECT_NEAR(m.steady_rms_hz, 0.02, 1e-6);
  ASSERT_EQ(m.settling_s.size(), 1u);
  // Never within 1% of the 1 Hz step: the 0.02 Hz offset stays; settling is "never" (NaN).
  EXPECT_TRUE(std::isnan(m.settling_s[0]));
  EXPECT_GT(m.max_abs_rate_hz, 0.6);  // 3 Hz held while the truth rose towards 4 Hz
}

TEST(Metrics, SettlingTimeOfALaggingEstimate) {
  const TruthSeries truth = staircase_truth();
  EstimateSeries e;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * 0.005;
    e.t_s.push_back(t);
    e.rate_hz.push_back(truth.rate_hz(t - 0.1));  // 100 ms late
    e.heading_rad.push_back(0);
    e.tracking.push_back(1);
    e.heading_valid.push_back(0);
  }
  const Metrics m = compute_metrics(e, truth);
  ASSERT_EQ(m.settling_s.size(), 1u);
  // Lag error = truth(t) - truth(t - 0.1) = e^{-(t-10)/0.2} (e^{0.5} - 1) < 0.01 for t - 10 > 0.83 s.
  EXPECT_NEAR(m.settling_s[0], 0.2 * std::log((std::exp(0.5) - 1) / 0.01), 0.01);
}

TEST(Metrics, AnEstimateThatNeverTracksHasNoErrorsToScore) {
  const TruthSeries truth = staircase_truth();
  EstimateSeries e;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * 0.005;
    e.t_s.push_back(t);
    e.rate_hz.push_back(truth.rate_hz(t));  // right, but it never says it is tracking
    e.heading_rad.push_back(truth.heading_rad(t));
    e.tracking.push_back(0);
    e.heading_valid.push_back(1);
  }
  const Metrics m = compute_metrics(e, truth);
  EXPECT_EQ(m.tracking_fraction, 0.0);
  EXPECT_LT(m.first_lock_s, 0.0);
  EXPECT_TRUE(std::isnan(m.rms_rate_hz));  // not a flattering 0
  EXPECT_TRUE(std::isnan(m.steady_std_hz));
  EXPECT_TRUE(std::isnan(m.heading_rms_deg));
}
