#pragma once
// Elementary functions on the per-sample paths of the estimators, where the general ones cost
// more than the rest of a filter update: angle wraps whose arguments are almost always in range
// already (or one turn off; flydar/common/frames.hpp's use fmod), and exp(-x) for the small x of
// one IMU period against a time constant. Same results as the general functions up to rounding.
#include <cmath>

#include "flydar/common/frames.hpp"

namespace flydar::rate {

// To (-pi, pi].
inline double wrap_pi_fast(double a) {
  if (a > -kPi && a <= kPi) return a;
  if (a > -3.0 * kPi && a <= 3.0 * kPi) return a > 0 ? a - kTwoPi : a + kTwoPi;
  return wrap_pi(a);
}
// To [0, 2 pi).
inline double wrap_2pi_fast(double a) {
  if (a >= 0 && a < kTwoPi) return a;
  if (a >= -kTwoPi && a < 2.0 * kTwoPi) {
    const double r = a < 0 ? a + kTwoPi : a - kTwoPi;
    if (r >= 0 && r < kTwoPi) return r;
  }
  return wrap_2pi(a);
}

// exp(-x): for 0 <= x < 0.03 its Taylor series to x^8 (the first term left out is below 1e-19 of
// the result: the same double as std::exp up to rounding); std::exp otherwise.
inline double exp_neg(double x) {
  if (!(x >= 0.0 && x < 0.03)) return std::exp(-x);
  // Horner in x with the coefficients (-1)^k / k!.
  double r = 1.0 / 40320.0;
  r = r * x - 1.0 / 5040.0;
  r = r * x + 1.0 / 720.0;
  r = r * x - 1.0 / 120.0;
  r = r * x + 1.0 / 24.0;
  r = r * x - 1.0 / 6.0;
  r = r * x + 0.5;
  r = r * x - 1.0;
  return r * x + 1.0;
}

}  // namespace flydar::rate
