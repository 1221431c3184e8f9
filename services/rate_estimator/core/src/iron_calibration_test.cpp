#include "flydar/rate_estimator/iron_calibration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using flydar::rate::IronCalibration;

TEST(IronCalibration, RecoversCentreAndShapeOfADistortedCircle) {
  // Field 0.3 G turning; soft iron [1.1 0.05; 0.05 0.9], hard iron (0.12, -0.07), noise 2 mG.
  IronCalibration cal;
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 0.002);
  for (int i = 0; i < 3000; ++i) {
    const double a = 0.37 * i;
    const double bx = 0.3 * std::cos(a), by = -0.3 * std::sin(a);
    cal.add(1.1 * bx + 0.05 * by + 0.12 + n(rng), 0.05 * bx + 0.9 * by - 0.07 + n(rng));
  }
  ASSERT_TRUE(cal.valid());
  EXPECT_NEAR(cal.centre_x(), 0.12, 1e-3);
  EXPECT_NEAR(cal.centre_y(), -0.07, 1e-3);
  // Calibrated points lie on the unit circle, and their phase is the heading (a symmetric soft
  // iron matrix does not rotate it).
  double worst_r = 0, worst_phase = 0;
  for (double a = 0; a < 6.28; a += 0.1) {
    const double bx = 0.3 * std::cos(a), by = -0.3 * std::sin(a);
    double ux = 0, uy = 0;
    cal.apply(1.1 * bx + 0.05 * by + 0.12, 0.05 * bx + 0.9 * by - 0.07, ux, uy);
    worst_r = std::max(worst_r, std::abs(std::hypot(ux, uy) - 1.0));
    const double d = std::remainder(std::atan2(-uy, ux) - a, 2 * M_PI);
    worst_phase = std::max(worst_phase, std::abs(d));
  }
  EXPECT_LT(worst_r, 0.01);
  EXPECT_LT(worst_phase, 0.01);
}

TEST(IronCalibration, WaitsUntilTheCircleIsCovered) {
  IronCalibration cal;
  for (int i = 0; i < 500; ++i) {
    const double a = 0.002 * i;  // a small arc only: not spinning
    cal.add(0.3 * std::cos(a), -0.3 * std::sin(a));
  }
  EXPECT_FALSE(cal.valid());
}

TEST(IronCalibration, CoverageBinsAgreeWithTheAngle) {
  // The bin search without trigonometry against floor(angle / bin width), for an even and an odd
  // number of bins, random directions and lengths (directions within 1e-9 rad of a bin edge, where
  // rounding may decide either way, are left out), the axes and the zero vector.
  for (int bins : {16, 7}) {
    flydar::rate::IronCalibrationConfig c;
    c.coverage_bins = bins;
    const IronCalibration cal(c);
    const double two_pi = 2.0 * std::acos(-1.0);
    auto expected = [&](double dx, double dy) {
      double a = std::atan2(dy, dx);
      if (a < 0) a += two_pi;
      return std::min(static_cast<std::size_t>(a / two_pi * bins), static_cast<std::size_t>(bins - 1));
    };
    std::mt19937 rng(static_cast<unsigned>(bins));
    std::uniform_real_distribution<double> angle(0.0, two_pi), length(1e-3, 10.0);
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
      const double a = angle(rng), r = length(rng);
      const double f = a / two_pi * bins;
      if (std::abs(f - std::round(f)) < 1e-9) continue;
      const double dx = r * std::cos(a), dy = r * std::sin(a);
      ASSERT_EQ(cal.bin_of(dx, dy), expected(dx, dy)) << "bins " << bins << " angle " << a;
      ++checked;
    }
    EXPECT_GT(checked, 19000);
    EXPECT_EQ(cal.bin_of(1.0, 0.0), 0u);
    EXPECT_EQ(cal.bin_of(0.0, 0.0), 0u);
    EXPECT_EQ(cal.bin_of(0.0, 1.0), expected(0.0, 1.0));
    EXPECT_EQ(cal.bin_of(-1.0, 0.0), expected(-1.0, 0.0));
    EXPECT_EQ(cal.bin_of(0.0, -1.0), expected(0.0, -1.0));
  }
}
