#include "flydar/rate_estimator/revolution_mean.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flydar/common/frames.hpp"

using namespace flydar;
using namespace flydar::rate;

namespace {

// A magnetometer's horizontal axes spinning at rate_hz about a hard-iron offset, sampled at
// mag_hz with +-jitter_s on the sample instants (deterministic pseudo-jitter).
void feed(RevolutionMean& m, double rate_hz, double mag_hz, double seconds, double phase, double jitter_s = 0.0) {
  const int n = static_cast<int>(seconds * mag_hz);
  for (int i = 0; i < n; ++i) {
    const double t = i / mag_hz + jitter_s * std::sin(1.7 * i * i);
    const double a = 2 * kPi * rate_hz * t + phase;
    m.add(static_cast<std::int64_t>(std::llround(t * 1e9)), 0.08 + 0.4 * std::cos(a), -0.05 - 0.4 * std::sin(a));
  }
}

}  // namespace

TEST(RevolutionMean, IsTheHardIronOffsetWhateverThePhase) {
  // 100 Hz samples of a 5.3 Hz spin (not a whole number of samples per revolution), with jitter:
  // the mean over the last revolution is the offset within 0.3 % of the amplitude at every phase.
  // An exponential mean with a 2 s time constant ripples by 0.4 / (2 pi 5.3 2) = 0.006 G.
  double worst = 0;
  for (int k = 0; k < 24; ++k) {
    RevolutionMean m(2.0);
    feed(m, 5.3, 100.0, 3.0 + k * 0.0071, 0.1 * k, 1e-4);
    double x = 0, y = 0;
    ASSERT_TRUE(m.mean(2 * kPi * 5.3, x, y));
    worst = std::max({worst, std::abs(x - 0.08), std::abs(y + 0.05)});
  }
  EXPECT_LT(worst, 0.0012);
  EXPECT_GT(worst, 0.0);  // a mean of samples, not a copy of the configuration
}

TEST(RevolutionMean, TheWrongRevolutionLeavesARipple) {
  // The window must be the revolution: a window 30 % too long leaves part of the sinusoid.
  double worst = 0;
  for (int k = 0; k < 24; ++k) {
    RevolutionMean m(2.0);
    feed(m, 5.3, 100.0, 3.0 + k * 0.0071, 0.1 * k);
    double x = 0, y = 0;
    m.mean(2 * kPi * 5.3 / 1.3, x, y);
    worst = std::max(worst, std::abs(x - 0.08));
  }
  EXPECT_GT(worst, 0.01);
}

TEST(RevolutionMean, ShortHistoryAndSlowSpinsUseWhatIsThere) {
  RevolutionMean m(0.5);
  double x = 1, y = 1;
  EXPECT_FALSE(m.mean(10.0, x, y));
  m.add(1'000'000'000, 0.2, 0.3);
  ASSERT_TRUE(m.mean(10.0, x, y));  // one sample: itself
  EXPECT_DOUBLE_EQ(x, 0.2);
  EXPECT_DOUBLE_EQ(y, 0.3);
  m.add(1'100'000'000, 0.4, 0.1);
  m.add(1'100'000'000, 9.0, 9.0);  // not after the previous sample: ignored
  m.add(1'050'000'000, 9.0, 9.0);  // before it: ignored
  ASSERT_TRUE(m.mean(0.0, x, y));  // the window (0.5 s) is longer than the 0.1 s held: all of it
  EXPECT_NEAR(x, 0.3, 1e-12);
  EXPECT_NEAR(y, 0.2, 1e-12);
  // At rest (rate 0) the window is max_window_s: the last 0.5 s only.
  RevolutionMean r(0.5);
  for (int i = 0; i <= 200; ++i) r.add(i * 10'000'000LL, i < 100 ? 1.0 : 3.0, 0.0);
  ASSERT_TRUE(r.mean(0.0, x, y));
  EXPECT_NEAR(x, 3.0, 1e-9);
  r.reset();
  EXPECT_FALSE(r.mean(0.0, x, y));
}
