#include "fast_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace flydar::rate {
namespace {

TEST(FastMath, SinCosAgreeWithTheLibraryToAFewUlp) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> turn(-20.0, 20.0);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    // Every quadrant boundary and its neighbours, then random angles.
    const double a = i < 200 ? (i - 100) * std::numbers::pi / 4.0 + (i % 3 - 1) * 1e-12 : turn(rng);
    double s = 0, c = 0;
    sincos_fast(a, s, c);
    worst = std::max({worst, std::abs(s - std::sin(a)), std::abs(c - std::cos(a))});
  }
  EXPECT_LT(worst, 1e-15);
  double s = 0, c = 0;
  sincos_fast(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  sincos_fast(1e7, s, c);  // beyond the reduction's range: the library's
  EXPECT_EQ(s, std::sin(1e7));
  sincos_fast(std::numeric_limits<double>::quiet_NaN(), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(FastMath, Atan2AgreesWithTheLibraryInEveryOctant) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> v(-3.0, 3.0);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double y = v(rng), x = v(rng);
    worst = std::max(worst, std::abs(atan2_fast(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-15);
  // Axes, the diagonals, the reduction's switch point tan(pi / 12), signed zeros, infinities.
  const double t = 2.0 - std::sqrt(3.0);
  const double cases[][2] = {{0, 1},  {1, 0},   {0, -1}, {-1, 0},   {1, 1},      {-1, -1}, {t, 1},
                             {1, t},  {-t, -1}, {0.0, -2.0}, {-0.0, -2.0}, {-0.0, 2.0}, {0, 0}, {-0.0, -0.0},
                             {1e-300, 1}, {1, 1e-300}, {std::numeric_limits<double>::infinity(), 1}};
  for (const auto& yx : cases) {
    EXPECT_NEAR(atan2_fast(yx[0], yx[1]), std::atan2(yx[0], yx[1]), 1e-15) << yx[0] << ", " << yx[1];
    EXPECT_EQ(std::signbit(atan2_fast(yx[0], yx[1])), std::signbit(std::atan2(yx[0], yx[1]))) << yx[0] << ", " << yx[1];
  }
  EXPECT_TRUE(std::isnan(atan2_fast(std::numeric_limits<double>::quiet_NaN(), 1.0)));
}

}  // namespace
}  // namespace flydar::rate
