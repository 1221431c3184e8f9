#include "flydar/eval_rate/crb.hpp"

#include <gtest/gtest.h>

using flydar::eval::crb_frequency_std_hz;

TEST(Crb, MatchesTheDesignDocumentsWorkedExample) {
  // Amplitude 0.45, sigma 0.01, 100 Hz, 1 s: 1.73 mHz from one axis, 1.23 mHz from two.
  EXPECT_NEAR(crb_frequency_std_hz(0.45, 0.01, 100, 1.0, 1), 1.73e-3, 0.01e-3);
  EXPECT_NEAR(crb_frequency_std_hz(0.45, 0.01, 100, 1.0, 2), 1.23e-3, 0.01e-3);
}

TEST(Crb, ScalesAsTheTheorySays) {
  const double base = crb_frequency_std_hz(0.4, 0.002, 100, 1.0, 2);
  EXPECT_NEAR(crb_frequency_std_hz(0.4, 0.004, 100, 1.0, 2) / base, 2.0, 1e-9);   // ~ sigma
  EXPECT_NEAR(crb_frequency_std_hz(0.4, 0.002, 100, 4.0, 2) / base, 1.0 / 8.0, 2e-3);  // ~ T^-3/2
}
