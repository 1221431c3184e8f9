#pragma once
// Accuracy metrics of a rate/heading estimate against truth (flydar-eval-rate and the benchmarks).
//
// Definitions (also in services/rate_estimator/README.md):
//  - RMS rate error: over every tick from the estimator's first "tracking" tick to the end
//    (ticks in other states count too: an estimator does not get to skip its bad moments).
//  - Steady state: ticks where the true rate moved less than steady_tol_hz over the preceding
//    steady_window_s; std = standard deviation of the error there, after removing each steady
//    segment's mean (bias reported separately).
//  - Settling time after a step of the command: time from the step until |estimate - truth|
//    stays below settle_fraction of the step size (until the next step or the end).
//  - Heading RMS: wrapped heading error over tracking ticks with a valid heading.
//  - Only ticks inside [from_s, to_s] count (NaN: no bound). active_window() gives the usual
//    choice: from settle_s after the command first spins the body up until it last spins, so the
//    acquisition from rest and the spin-down to rest are not scored (the time to first lock is
//    reported instead).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace flydar::eval {

struct EstimateSeries {
  std::vector<double> t_s, rate_hz, heading_rad;
  std::vector<std::uint8_t> tracking;       // 1 if the estimator said "tracking"
  std::vector<std::uint8_t> heading_valid;
};

// Truth sampled at arbitrary instants (interpolated linearly; heading unwrapped internally).
class TruthSeries {
 public:
  TruthSeries() = default;
  TruthSeries(std::vector<double> t_s, std::vector<double> rate_hz, std::vector<double> heading_rad,
              std::vector<double> command_hz = {});
  double rate_hz(double t) const;
  double heading_rad(double t) const;  // [0, 2 pi)
  double command_hz(double t) const;
  bool empty() const { return t_.empty(); }
  double start() const { return t_.front(); }
  double end() const { return t_.back(); }
  // [first instant the command exceeds min_hz + settle_s, last instant it does]; the whole
  // series if there is no command.
  std::pair<double, double> active_window(double min_hz = 0.5, double settle_s = 3.0) const;
  // Instants where the command changed by more than min_step_hz (with the step size).
  std::vector<std::pair<double, double>> command_steps(double min_step_hz = 0.05) const;
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& rates() const { return rate_; }

 private:
  std::size_t index(double t, double& f) const;
  std::vector<double> t_, rate_, unwrapped_, command_;
};

struct MetricsConfig {
  double steady_window_s = 1.0;
  double steady_tol_hz = 0.005;
  double settle_fraction = 0.01;
  double min_step_hz = 0.05;
  double from_s = std::numeric_limits<double>::quiet_NaN();
  double to_s = std::numeric_limits<double>::quiet_NaN();
};

// An estimate that never says "tracking" has no errors to score: its error figures are NaN (not
// a flattering 0) and tracking_fraction 0.
struct Metrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::size_t ticks = 0;
  double first_lock_s = -1;        // first tracking tick, s after the estimate's first tick
  double tracking_fraction = 0;    // of ticks after the first lock
  double rms_rate_hz = kNaN;
  double max_abs_rate_hz = kNaN;
  std::size_t steady_ticks = 0;
  double steady_rms_hz = kNaN;
  double steady_std_hz = kNaN;     // segment means removed
  double steady_bias_hz = kNaN;    // mean error in steady state
  double heading_rms_deg = kNaN;
  double heading_bias_deg = kNaN;
  std::vector<double> settling_s;  // one per command step (NaN: never settled)
  double settling_median_s = kNaN;
};

Metrics compute_metrics(const EstimateSeries& est, const TruthSeries& truth, const MetricsConfig& config = {});

}  // namespace flydar::eval
