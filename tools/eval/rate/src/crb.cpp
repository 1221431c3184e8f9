#include "flydar/eval_rate/crb.hpp"

#include <cmath>
#include <numbers>

namespace flydar::eval {

double crb_frequency_std_hz(double amplitude, double sigma, double sample_hz, double window_s, int axes) {
  const double n = std::floor(window_s * sample_hz);
  if (n < 2 || amplitude <= 0 || sigma <= 0) return NAN;
  const double eta = amplitude * amplitude / (2 * sigma * sigma);
  const double two_pi = 2 * std::numbers::pi;
  double var = 12.0 * sample_hz * sample_hz / (two_pi * two_pi * eta * n * (n * n - 1));
  if (axes >= 2) var /= 2;
  return std::sqrt(var);
}

}  // namespace flydar::eval
