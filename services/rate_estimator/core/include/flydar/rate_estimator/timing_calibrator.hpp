#pragma once
// The magnetometer's timing offset, measured against the gyro.
//
// The sample-instant model (mag_timing.hpp) knows when a reading was delivered, within the IMU
// period; what it cannot know is a constant part: where in that period the samples really fall
// when the clocks are commensurate (PX4: 200 Hz IMU, 100 Hz magnetometer), and the sensor's own
// conversion/bus latency. An offset eps in the instants shows up as a heading error -w eps,
// invisible at one rate but proportional to it: while the gyro can be trusted its integral is
// the true heading change, so the magnetometer phase minus the gyro-integrated heading is
//     y = -c - d t - w eps      (c: heading offset of the run, d: residual gyro bias)
// and a least-squares fit of y on [1, t, w] over each stretch of trusted gyro (a "run") gives
// eps with its variance. Runs are combined by inverse-variance weighting; a run whose rate hardly
// changed contributes nothing. This is the identification of a time offset between two sensors
// from their motion, as in camera-IMU temporal calibration (e.g. Furgale, Rehder, Siegwart,
// "Unified temporal and spatial calibration for multi-sensor systems", IROS 2013), reduced to one
// axis and one unknown.
#include <cstdint>

namespace flydar::rate {

struct TimingCalibratorConfig {
  double min_run_s = 0.3;       // shorter runs are ignored
  double min_rate_spread = 1.0; // rad/s: a run must change its rate by this much (std) to count
};

class TimingCalibrator {
 public:
  explicit TimingCalibrator(const TimingCalibratorConfig& config = {});
  // Every IMU sample: the gyro (if trusted) integrates the heading; dt since the previous sample.
  void on_gyro(double t, double dt, double w, bool trusted);
  // A magnetometer phase at model instant t - age (t: the IMU sample carrying it), gyro trusted.
  // model_range: the sample-instant model's uncertainty; when it narrows the model's instants
  // move, and a run spanning that is discarded (its errors would follow the rate's trend).
  void on_mag(double t, double age, double phase, double w, double model_range = 0);
  // Combined estimate (0 until a run counted; the current run is folded in every 100 samples)
  // and its variance (prior_var until then).
  double offset_s() const { return offset_; }
  double variance_s2(double prior_var) const;
  std::uint64_t runs_used() const { return runs_used_; }
  void reset();

 private:
  void end_run();
  // The current run's estimate (false if it does not count yet).
  bool run_estimate(double& eps, double& var) const;
  void combine();
  TimingCalibratorConfig config_;
  bool in_run_ = false;
  double run_start_ = 0, t0_ = 0;
  double heading_ = 0;       // gyro-integrated heading in the run
  double last_y_ = 0;
  bool have_y_ = false;
  double g_ = 0;             // latest gyro (rate over the last IMU interval)
  // Normal equations of y on [1, t, w].
  double a_[3][3] = {}, b_[3] = {}, yy_ = 0;
  int n_ = 0;
  double t_last_ = 0;
  double run_range_ = 0;
  double info_ = 0, weighted_ = 0;  // sum 1/var, sum eps/var over closed runs
  double total_info_ = 0;           // including the current run
  double offset_ = 0;
  std::uint64_t runs_used_ = 0;
};

}  // namespace flydar::rate
