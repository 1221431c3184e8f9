#include "flydar/plot/ticks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>

namespace flydar::plot {
namespace {

double mantissa(double step) { return step / std::pow(10.0, std::floor(std::log10(step) + 1e-9)); }

TEST(Ticks, KnownRanges) {
  EXPECT_DOUBLE_EQ(nice_step(10.0, 6), 2.0);
  EXPECT_DOUBLE_EQ(nice_step(1.0, 5), 0.5);
  EXPECT_DOUBLE_EQ(nice_step(100.0, 11), 10.0);
  const Ticks t = nice_ticks(-0.3, 1.27, 6);
  EXPECT_DOUBLE_EQ(t.step, 0.5);
  ASSERT_EQ(t.values.size(), 3u);
  EXPECT_DOUBLE_EQ(t.values[0], 0.0);
  EXPECT_DOUBLE_EQ(t.values[2], 1.0);
  EXPECT_EQ(format_tick(t.values[1], t), "0.5");
}

TEST(Ticks, NiceNumbersCoveringTheRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-6.0, 7.0), unit(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, exponent(rng));
    double lo = unit(rng) * scale, hi = unit(rng) * scale;
    if (lo > hi) std::swap(lo, hi);
    if (hi - lo < scale * 1e-3) continue;
    const int max_ticks = 3 + trial % 8;
    const Ticks t = nice_ticks(lo, hi, max_ticks);
    const double m = mantissa(t.step);
    EXPECT_TRUE(std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9) << t.step;
    ASSERT_FALSE(t.values.empty()) << lo << " " << hi;
    EXPECT_LE(static_cast<int>(t.values.size()), max_ticks);
    EXPECT_LT(t.values.front() - lo, t.step * (1 + 1e-9));  // no untickable gap at either end
    EXPECT_LT(hi - t.values.back(), t.step * (1 + 1e-9));
    std::set<std::string> labels;
    for (std::size_t i = 0; i < t.values.size(); ++i) {
      EXPECT_GE(t.values[i], lo - t.step * 1e-9);
      EXPECT_LE(t.values[i], hi + t.step * 1e-9);
      EXPECT_NEAR(t.values[i] / t.step, std::round(t.values[i] / t.step), 1e-6);
      if (i > 0) {
        EXPECT_NEAR(t.values[i] - t.values[i - 1], t.step, t.step * 1e-9);
      }
      labels.insert(format_tick(t.values[i], t));
    }
    EXPECT_EQ(labels.size(), t.values.size()) << "labels must tell the ticks apart";
  }
}

TEST(Ticks, NiceBoundsEncloseTheRange) {
  double lo = 0.13, hi = 9.71;
  nice_bounds(lo, hi, 6);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 10.0);
  lo = -47.0, hi = -3.0;
  nice_bounds(lo, hi, 5);
  EXPECT_DOUBLE_EQ(lo, -60.0);  // step 20
  EXPECT_DOUBLE_EQ(hi, 0.0);
}

TEST(Ticks, LabelsAreShortAndNeverNegativeZero) {
  Ticks t = nice_ticks(-1.0, 1.0, 5);
  EXPECT_EQ(format_tick(-1e-17, t), "0.0");  // step 0.5: one decimal, no minus sign
  EXPECT_EQ(format_tick(-0.5, t), "-0.5");
  t = nice_ticks(0.0, 0.3, 7);
  EXPECT_EQ(format_tick(0.15, t), "0.15");
  t = nice_ticks(0.0, 4e7, 5);
  EXPECT_TRUE(t.scientific);
  EXPECT_EQ(format_tick(2e7, t), "2e+07");
  t = nice_ticks(0.0, 3e-5, 4);
  EXPECT_TRUE(t.scientific);
  t = nice_ticks(0.0, 120.0, 7);
  EXPECT_EQ(format_tick(100.0, t), "100");
}

TEST(Ticks, DegenerateRangesGiveNoTicks) {
  EXPECT_TRUE(nice_ticks(3.0, 3.0, 5).values.empty());
  EXPECT_TRUE(nice_ticks(std::nan(""), 3.0, 5).values.empty());
  EXPECT_TRUE(nice_ticks(0.0, std::numeric_limits<double>::infinity(), 5).values.empty());
  EXPECT_EQ(nice_ticks(5.0, 0.0, 6).values.size(), 6u);  // swapped bounds are fine
}

}  // namespace
}  // namespace flydar::plot
