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
// eps with its variance; fitted beside them are the first and second harmonics of the heading
// (what the iron calibration leaves) and a first harmonic whose amplitude grows with w^2 (the
// motor current's field, throttle ~ w^2: a hard-iron offset that changes with the rate, which the
// iron fit averages over). A spin-up sweeps the heading slowly while the rate climbs: an error
// that depends on the heading and the throttle would otherwise pass for an offset (it did: up to
// 0.5 ms, depending on the heading at rest). Runs are combined by inverse-variance weighting; a run whose rate hardly
// changed contributes nothing. The raw magnetometer readings of a run are kept, and their phases
// computed with the latest iron calibration whenever the run is evaluated, so a spin-up that
// happened while the calibration was still young is still usable; a re-evaluation replaces a run's
// estimate only if it fits better (the motor's field changes the iron with the throttle: the fit
// of a later, faster phase of the flight can explain an earlier run worse than its own did). This is the identification of
// a time offset between two sensors from their motion, as in camera-IMU temporal calibration
// (e.g. Furgale, Rehder, Siegwart, "Unified temporal and spatial calibration for multi-sensor
// systems", IROS 2013), reduced to one axis and one unknown.
#include <cstdint>
#include <vector>

namespace flydar::rate {

struct TimingCalibratorConfig {
  double min_run_s = 0.3;       // shorter runs are ignored
  int harmonics = 2;            // heading harmonics fitted beside the offset (iron calibration errors)
  bool motor_field = true;      // and a first harmonic growing with w^2: the motor current's field
                                // (throttle ~ w^2) shifts the hard iron the iron fit averages over
  double max_run_s = 8.0;       // longer stretches are split into runs of at least this length (once
                                // their rate spread counts): over each the gyro bias is a constant
                                // plus a drift, which over minutes it is not (its random walk would
                                // pass for an offset while the rate climbs)
  double min_rate_spread = 1.0; // rad/s: a run must change its rate by this much (std) to count
  int max_run_samples = 4096;   // magnetometer samples kept per run (the oldest are dropped)
  int evaluate_every = 200;     // first evaluation of the current run after this many magnetometer
                                // samples, then at twice as many each time (the cost per sample
                                // stays bounded), once the run is full every max_run_samples
  int max_kept_runs = 8;        // closed runs kept for re-evaluation
  double max_model_shift_s = 2e-3;  // the sample-instant model moved its instants this far: run restarts.
                                    // Smaller moves are re-referenced at the fit (a sample's instant
                                    // moves with the model); restarting at 0.1 ms lost the spin-up run
                                    // to a few us of stamp noise: no calibration, 2-4 deg of heading
};

class TimingCalibrator {
 public:
  // The current iron calibration as the affine map of a raw magnetometer reading onto the unit
  // circle, u = W (m - c) (its phase atan2(-uy, ux) is the heading); false if there is none yet.
  // A plain value, so that the fits' loops over stored readings inline it.
  struct UnitOf {
    bool valid = true;
    double cx = 0, cy = 0;
    double w[2][2] = {{1, 0}, {0, 1}};
    bool operator()(double mx, double my, double& ux, double& uy) const {
      if (!valid) return false;
      const double dx = mx - cx, dy = my - cy;
      ux = w[0][0] * dx + w[0][1] * dy;
      uy = w[1][0] * dx + w[1][1] * dy;
      return true;
    }
  };

  explicit TimingCalibrator(const TimingCalibratorConfig& config = {});
  // Every IMU sample: the gyro (if trusted) integrates the heading; dt since the previous sample;
  // w the gyro's mean rate over that interval.
  void on_gyro(double t, double dt, double w, bool trusted, const UnitOf& unit_of);
  // A raw magnetometer reading at model instant t - age (t: the IMU sample carrying it), with
  // the rate w. model_range: the sample-instant model's uncertainty, model_shift how far it moved
  // its instants since the previous reading (MagTiming::Estimate::shift_s); when it narrows or
  // moves them by max_model_shift_s net, the instants of the run so far are not those of the model
  // any more, and the run starts again.
  void on_mag(double t, double age, double mx, double my, double w, double model_range, double model_shift,
              const UnitOf& unit_of);
  // Re-evaluates every kept run with the current iron calibration (call when it has improved).
  void refresh(const UnitOf& unit_of);
  // Combined estimate of the runs alone (0 until a run counted).
  double offset_s() const { return offset_; }
  // With a zero-mean prior of variance prior_var (what the sample-instant model says): the
  // posterior mean, so that a short, weak run cannot move the offset further than it deserves.
  double offset_s(double prior_var) const;
  // Posterior variance (prior_var until a run counted).
  double variance_s2(double prior_var) const;
  std::uint64_t runs_used() const { return runs_used_; }
  void reset();

 private:
  struct Sample {
    double t, age, mx, my, w, gyro_heading;
    double shift;  // the model's total shift when taken: the fit re-references it to the run's last sample
  };
  struct Run {
    std::vector<Sample> samples;  // in time order
    double eps = 0, var = 0;      // its best estimate so far (the iron fit that explains it best)
    double shift_at = 0;          // total model shift when it closed
  };
  void start_run();
  void end_run(const UnitOf& unit_of);
  bool run_estimate(const std::vector<Sample>& run, std::size_t head, const UnitOf& unit_of, double& eps,
                    double& var) const;
  void combine(const UnitOf& unit_of);

  TimingCalibratorConfig config_;
  bool in_run_ = false;
  double heading_ = 0;  // gyro-integrated heading in the run, wrapped to (-pi, pi]
  double g_ = 0;        // latest gyro (mean rate over the last IMU interval)
  double run_range_ = 0;
  double run_shift_ = 0;  // net model shift in the run
  double total_shift_ = 0;  // net model shift since the start
  std::vector<Sample> run_;
  std::size_t run_head_ = 0;  // ring start once full
  std::size_t run_count_ = 0;  // samples added to the run since it started
  double run_w_ = 0, run_w2_ = 0;  // sums of the rate and its square over them
  std::size_t next_evaluation_ = 0;
  std::vector<Run> closed_;          // kept closed runs (newest last)
  double info_ = 0, weighted_ = 0;  // closed runs: sum 1/var, sum (eps - shift_at)/var
  double retired_info_ = 0, retired_weighted_ = 0;  // of closed runs no longer kept
  double total_info_ = 0;           // including the current run
  double total_weighted_ = 0;
  double offset_ = 0;
  std::uint64_t runs_used_ = 0;
};

}  // namespace flydar::rate
