#include "flydar/common/frames.hpp"

#include <gtest/gtest.h>

using namespace flydar;

TEST(Frames, Wrap) {
  EXPECT_NEAR(wrap_2pi(-0.1), kTwoPi - 0.1, 1e-12);
  EXPECT_NEAR(wrap_2pi(7.0), 7.0 - kTwoPi, 1e-12);
  EXPECT_NEAR(wrap_pi(kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(wrap_pi(-kPi), kPi, 1e-12);
  EXPECT_GE(wrap_2pi(-1e-18), 0.0);
  EXPECT_LT(wrap_2pi(-1e-18), kTwoPi);
}

TEST(Frames, CompassToEnu) {
  EXPECT_NEAR(compass_to_enu(0.0), kPi / 2, 1e-12);          // north
  EXPECT_NEAR(compass_to_enu(kPi / 2), 0.0, 1e-12);          // east
  EXPECT_NEAR(std::abs(compass_to_enu(3 * kPi / 2)), kPi, 1e-12);  // west
  for (double a = -3; a < 3; a += 0.37) EXPECT_NEAR(wrap_pi(compass_to_enu(enu_to_compass(a)) - a), 0.0, 1e-12);
}
