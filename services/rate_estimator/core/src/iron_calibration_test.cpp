#include "flydar/rate_estimator/iron_calibration.hpp"

#include <gtest/gtest.h>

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
