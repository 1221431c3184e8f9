#pragma once
// Angle wraps for the per-sample paths of the estimators: the arguments are almost always in
// range already (or one turn off), where the general wraps of flydar/common/frames.hpp (fmod)
// cost more than the rest of a filter update. Same results as those up to rounding.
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

}  // namespace flydar::rate
