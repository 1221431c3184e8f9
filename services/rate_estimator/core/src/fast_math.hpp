#pragma once
// sin/cos and atan2 for the estimators' per-sample paths, accurate to a few units in the last place
// (tested against the standard library in fast_math_test.cpp) at about half the time of the
// library's correctly rounded versions, which check and branch for the hard cases of rounding.
// Classic argument reduction and series (e.g. Muller, "Elementary Functions: Algorithms and
// Implementation", 3rd ed. 2016, chapters 11-12): sin/cos by the quadrant of a (Cody-Waite, pi/2
// in two parts: fdlibm's constants) and their Taylor series on [-pi/4, pi/4]; atan2 by the octant
// and atan(t) = pi/6 + atan((sqrt(3) t - 1) / (t + sqrt(3))) down to |t| <= tan(pi/12), then the
// Taylor series of atan. Truncation errors below 1e-17; beyond |a| = 1e6 or for non-finite input
// the library's functions are used.
#include <cmath>
#include <limits>
#include <numbers>

namespace flydar::rate {

namespace detail {
// sin(r) - r and cos(r) - 1 on |r| <= pi/4 as polynomials in z = r^2 (Taylor through r^17, r^16).
inline double sin_tail(double r, double z) {
  constexpr double s3 = -1.0 / 6.0, s5 = 1.0 / 120.0, s7 = -1.0 / 5040.0, s9 = 1.0 / 362880.0,
                   s11 = -1.0 / 39916800.0, s13 = 1.0 / 6227020800.0, s15 = -1.0 / 1307674368000.0,
                   s17 = 1.0 / 355687428096000.0;
  return r * z * (s3 + z * (s5 + z * (s7 + z * (s9 + z * (s11 + z * (s13 + z * (s15 + z * s17)))))));
}
inline double cos_tail(double z) {
  constexpr double c2 = -0.5, c4 = 1.0 / 24.0, c6 = -1.0 / 720.0, c8 = 1.0 / 40320.0, c10 = -1.0 / 3628800.0,
                   c12 = 1.0 / 479001600.0, c14 = -1.0 / 87178291200.0, c16 = 1.0 / 20922789888000.0;
  return z * (c2 + z * (c4 + z * (c6 + z * (c8 + z * (c10 + z * (c12 + z * (c14 + z * c16)))))));
}
}  // namespace detail

// s = sin(a), c = cos(a).
inline void sincos_fast(double a, double& s, double& c) {
  if (!(std::abs(a) < 1e6)) {
    s = std::sin(a);
    c = std::cos(a);
    return;
  }
  constexpr double two_over_pi = 2.0 / std::numbers::pi;
  constexpr double pio2_hi = 1.57079632673412561417e+00;  // pi/2 = pio2_hi + pio2_lo, pio2_hi with
  constexpr double pio2_lo = 6.07710050650619224932e-11;  // 33 bits: k pio2_hi exact for |k| < 2^20
  const long k = static_cast<long>(a * two_over_pi + (a < 0 ? -0.5 : 0.5));  // nearest quadrant
  const double kd = static_cast<double>(k);
  const double r = (a - kd * pio2_hi) - kd * pio2_lo;
  const double z = r * r;
  const double sr = r + detail::sin_tail(r, z);
  const double cr = 1.0 + detail::cos_tail(z);
  switch (k & 3) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

// atan2(y, x) in [-pi, pi].
inline double atan2_fast(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!(ax < inf && ay < inf) || (ax == 0 && ay == 0)) return std::atan2(y, x);
  constexpr double pi = std::numbers::pi, sqrt3 = std::numbers::sqrt3;
  constexpr double tan_pi_12 = 0.26794919243112270;  // 2 - sqrt(3)
  const bool steep = ay > ax;
  const double t = steep ? ax / ay : ay / ax;  // in [0, 1]
  double base = 0, u = t;
  if (t > tan_pi_12) {
    base = pi / 6.0;
    u = (sqrt3 * t - 1.0) / (t + sqrt3);  // |u| <= tan(pi/12)
  }
  // atan(u) = u - u^3/3 + u^5/5 - ... through u^29 (the next term < 1e-18).
  const double z = u * u;
  double p = -1.0 / 29.0;
  p = 1.0 / 27.0 + z * p;
  p = -1.0 / 25.0 + z * p;
  p = 1.0 / 23.0 + z * p;
  p = -1.0 / 21.0 + z * p;
  p = 1.0 / 19.0 + z * p;
  p = -1.0 / 17.0 + z * p;
  p = 1.0 / 15.0 + z * p;
  p = -1.0 / 13.0 + z * p;
  p = 1.0 / 11.0 + z * p;
  p = -1.0 / 9.0 + z * p;
  p = 1.0 / 7.0 + z * p;
  p = -1.0 / 5.0 + z * p;
  p = 1.0 / 3.0 + z * p;
  double a = base + (u - u * z * p);
  if (steep) a = pi / 2.0 - a;
  if (x < 0) a = pi - a;
  return std::signbit(y) ? -a : a;
}

}  // namespace flydar::rate
