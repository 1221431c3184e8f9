#pragma once
// Test helpers: run an estimator over a synthetic run and measure it against the truth.
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/rate_estimator/tick_driver.hpp"
#include "synthetic.hpp"

namespace flydar::rate::testing {

struct RunStats {
  std::vector<RateOutput> ticks;
  double rms_rate_hz = 0;       // over tracking ticks in [from_s, to_s)
  double max_rate_hz = 0;
  double rms_heading_deg = 0;
  double tracking_fraction = 0;
  double first_tracking_s = -1;
};

inline RunStats run_estimator(Estimator& est, const SyntheticRun& run, double tick_hz = 200.0, double from_s = 0.0,
                              double to_s = 1e9, const std::function<void(ImuInput&)>& mutate = {}) {
  RunStats r;
  TickDriver driver(est, tick_hz);
  for (ImuInput s : run.samples) {
    if (mutate) mutate(s);
    driver.add(s, [&](const RateOutput& o) { r.ticks.push_back(o); });
  }
  double se = 0, sh = 0;
  std::size_t n = 0, nh = 0, in_window = 0;
  for (const auto& o : r.ticks) {
    const double t = ns_to_s(o.t_ns);
    if (o.state == State::Tracking && r.first_tracking_s < 0) r.first_tracking_s = t;
    if (t < from_s || t >= to_s) continue;
    ++in_window;
    if (o.state != State::Tracking) continue;
    const double e = rad_s_to_hz(o.rate_rad_s - run.truth.rate_at(t));
    se += e * e;
    r.max_rate_hz = std::max(r.max_rate_hz, std::abs(e));
    ++n;
    if (o.heading_valid) {
      const double eh = rad_to_deg(wrap_pi(o.heading_rad - run.truth.heading_at(t)));
      sh += eh * eh;
      ++nh;
    }
  }
  r.rms_rate_hz = n ? std::sqrt(se / static_cast<double>(n)) : std::numeric_limits<double>::quiet_NaN();
  r.rms_heading_deg = nh ? std::sqrt(sh / static_cast<double>(nh)) : std::numeric_limits<double>::quiet_NaN();
  r.tracking_fraction = in_window ? static_cast<double>(n) / static_cast<double>(in_window) : 0;
  return r;
}

// The rig-like staircase: from 3 to 11 Hz in 15 steps of `step_s` (through the 5.56 Hz gyro limit).
inline SyntheticConfig staircase(double step_s = 4.0) {
  SyntheticConfig c;
  c.command.clear();
  for (int i = 0; i < 15; ++i) c.command.push_back({i * step_s, 3.0 + i * (8.0 / 14.0)});
  c.duration_s = 15 * step_s;
  return c;
}

}  // namespace flydar::rate::testing
