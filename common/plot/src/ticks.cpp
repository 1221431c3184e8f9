#include "flydar/plot/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace flydar::plot {

double nice_step(double span, int max_ticks) {
  span = std::abs(span);
  if (!std::isfinite(span) || span <= 0.0) return 0.0;
  max_ticks = std::max(max_ticks, 2);
  // Ticks on [0, span] at multiples of s: floor(span / s) + 1 of them (at most).
  const double raw = span / (max_ticks - 1);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double mantissa : {1.0, 2.0, 5.0, 10.0}) {
    const double step = mantissa * decade;
    if (step >= raw * (1.0 - 1e-12)) return step;
  }
  return 10.0 * decade;
}

Ticks nice_ticks(double lo, double hi, int max_ticks) {
  Ticks t;
  if (lo > hi) std::swap(lo, hi);
  t.step = nice_step(hi - lo, max_ticks);
  if (t.step <= 0.0 || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double first = std::ceil(lo / t.step - 1e-9);
  const double last = std::floor(hi / t.step + 1e-9);
  for (double k = first; k <= last; k += 1.0) {
    double v = k * t.step;
    if (std::abs(v) < t.step * 1e-9) v = 0.0;
    t.values.push_back(v);
  }
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  const int step_exp = static_cast<int>(std::floor(std::log10(t.step) + 1e-9));
  t.scientific = magnitude >= 1e6 || t.step < 1e-4;
  if (t.scientific) {
    const int top_exp = magnitude > 0.0 ? static_cast<int>(std::floor(std::log10(magnitude))) : step_exp;
    t.decimals = std::clamp(top_exp - step_exp, 0, 8);
  } else {
    t.decimals = std::max(0, -step_exp);
  }
  return t;
}

void nice_bounds(double& lo, double& hi, int max_ticks) {
  if (lo > hi) std::swap(lo, hi);
  const double step = nice_step(hi - lo, max_ticks);
  if (step <= 0.0) return;
  lo = std::floor(lo / step + 1e-9) * step;
  hi = std::ceil(hi / step - 1e-9) * step;
}

namespace {
std::string format_fixed_zero(int decimals) { return decimals > 0 ? "0." + std::string(static_cast<std::size_t>(decimals), '0') : "0"; }
}  // namespace

std::string format_tick(double value, const Ticks& ticks) {
  if (ticks.step > 0.0 && std::abs(value) < ticks.step * 1e-6) value = 0.0;
  if (value == 0.0) return ticks.scientific ? "0" : format_fixed_zero(ticks.decimals);
  char buf[64];
  std::snprintf(buf, sizeof(buf), ticks.scientific ? "%.*e" : "%.*f", ticks.decimals, value);
  std::string s = buf;
  if (s.rfind('-', 0) == 0 && s.find_first_of("123456789") == std::string::npos) s.erase(0, 1);
  return s;
}

}  // namespace flydar::plot
