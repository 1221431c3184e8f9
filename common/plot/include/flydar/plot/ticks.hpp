#pragma once
// Axis ticks at "nice" numbers: multiples of 1, 2 or 5 times a power of ten (the classic
// labelling of Heckbert, "Nice numbers for graph labels", Graphics Gems, 1990), and their labels.
#include <string>
#include <vector>

namespace flydar::plot {

struct Ticks {
  double step = 0.0;           // distance between ticks (1, 2 or 5 x 10^k)
  std::vector<double> values;  // multiples of step inside the range, ascending
  int decimals = 0;            // digits after the point a label needs to show the step
  bool scientific = false;     // labels in exponent form (very large or very small numbers)
};

// The smallest nice step that puts at most max_ticks ticks on a range of length `span`.
double nice_step(double span, int max_ticks);

// Ticks inside [lo, hi] (inclusive, with a tolerance of 1e-9 step). lo > hi is swapped; a
// degenerate or non-finite range gives no ticks.
Ticks nice_ticks(double lo, double hi, int max_ticks);

// [lo, hi] widened outwards to multiples of nice_step(hi - lo, max_ticks).
void nice_bounds(double& lo, double& hi, int max_ticks);

// The label of one tick: fixed with ticks.decimals digits, or exponent form (zero as "0"); never "-0".
std::string format_tick(double value, const Ticks& ticks);

}  // namespace flydar::plot
