#pragma once
// A smooth random signal: a sum of sinusoids with random frequencies (log-uniform between
// 1/(4 T) and 2/T for time scale T) and phases, scaled to a given rms. Unlike a filtered white
// noise it can be evaluated, with its first two derivatives, at any instant without state, which
// keeps positions, velocities and accelerations exactly consistent.
#include <array>
#include <cmath>
#include <numbers>

#include "rng.hpp"

namespace flydar::sim {

class SmoothNoise {
 public:
  static constexpr int kTerms = 6;
  SmoothNoise() = default;
  SmoothNoise(double rms, double time_scale_s, Rng& rng) {
    const double amp = rms * std::sqrt(2.0 / kTerms);
    const double f_lo = 1.0 / (4.0 * time_scale_s);
    const double f_hi = 2.0 / time_scale_s;
    for (int i = 0; i < kTerms; ++i) {
      const double f = f_lo * std::pow(f_hi / f_lo, rng.uniform());
      w_[i] = 2.0 * std::numbers::pi * f;
      phase_[i] = rng.uniform(0.0, 2.0 * std::numbers::pi);
      amp_[i] = time_scale_s > 0 ? amp : 0.0;
    }
  }
  double value(double t) const {
    double v = 0.0;
    for (int i = 0; i < kTerms; ++i) v += amp_[i] * std::sin(w_[i] * t + phase_[i]);
    return v;
  }
  double rate(double t) const {
    double v = 0.0;
    for (int i = 0; i < kTerms; ++i) v += amp_[i] * w_[i] * std::cos(w_[i] * t + phase_[i]);
    return v;
  }
  double accel(double t) const {
    double v = 0.0;
    for (int i = 0; i < kTerms; ++i) v -= amp_[i] * w_[i] * w_[i] * std::sin(w_[i] * t + phase_[i]);
    return v;
  }

 private:
  std::array<double, kTerms> w_{};
  std::array<double, kTerms> phase_{};
  std::array<double, kTerms> amp_{};
};

}  // namespace flydar::sim
