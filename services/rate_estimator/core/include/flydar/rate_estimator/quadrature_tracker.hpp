#pragma once
// The project's own spin-rate and heading estimator ("own").
//
// Where the paper's EKF (paper_ekf.hpp) feeds one magnetometer axis into a linear-prediction
// model, this estimator uses the two horizontal axes as the quadrature pair they are: after an
// online hard/soft-iron calibration (iron_calibration.hpp) the phase of (m_x, m_y) IS the heading
// from magnetic north. A Kalman filter tracks
//   x = [psi  unwrapped heading, rad
//        w    rate, rad/s
//        c    the rate it is heading for, rad/s
//        b    gyro bias (true rate - gyro z), rad/s
//        d    residual magnetometer timing offset, s (consider parameter, see below)
//        e    centripetal measurement offset, m/s^2
//        gc, gs  gravity leaking into the centripetal measurement through the spin axis' tilt,
//             m/s^2: fixed in the world, it turns with the heading in the body, g_c cos psi + g_s sin psi]
// The rate follows its target through first-order dynamics, dw/dt = (c - w) / tau (a rotor
// answers throttle that way; tau = rate_time_constant_s) and the target is a random walk (the
// pilot, the rig's staircase): after a step of the target the filter predicts the exponential
// approach instead of overshooting and ringing as a rate + rate-derivative model does.
// Measurements, each with an innovation gate:
//   - magnetometer phase, at its own instant t - age - eps - d: age from the set-membership
//     sample-instant model (mag_timing.hpp), the grid's jitter as white noise; eps the constant
//     part that model cannot see (where in the IMU period commensurate clocks put the samples, the
//     sensor's latency), measured against the gyro whenever the rate changes while the gyro is
//     trusted (timing_calibrator.hpp: from the first sample on, so that the spin-up, where the
//     rate changes most and before the filter has locked, counts); d what is left unknown of eps,
//     carried as a "consider" parameter (Schmidt-Kalman: its variance enters every update, it is
//     not corrected) or, with estimate_timing, a state (observable through rate changes alone,
//     weakly in flight: off by default); phase
//     noise estimated online from the calibrated circle's radial scatter; innovation wrapped;
//   - gyro z, h = w(t - a) - b, whenever it can be trusted (PX4 averages it over the IMU interval
//     T: a = T/2 for a continuous mean, (T - dt)/2 for the mean of point samples dt apart,
//     gyro_sample_hz = 1/dt; such means add up to the heading dt/2 after the stamps, which the
//     timing calibrator allows for): not clipped, inside its range by a
//     margin, and consistent with the tracked rate (a reading inside the range while the tracked
//     rate is beyond it comes from an inverting part, ICM-206xx style: counted "gyro_inverted");
//     a trusted reading far from the prediction means the rate jumped: the rate's uncertainty is
//     widened by the surprise and the reading taken ("gyro_jump");
//   - centripetal acceleration, h = |r| w^2 + e + gc cos psi + gs sin psi (centripetal.hpp; the
//     tilt terms would otherwise ripple the rate at the spin frequency), once its geometry has been
//     calibrated against the trusted gyro: a direct rate measurement at the IMU rate that the
//     gyro's range does not limit; two surprises in a row of the same sign are a rate jump
//     ("accel_jump", handled as the gyro's), a single one an outlier ("accel_gated").
// Manoeuvres: the target's walk is small while the normalised innovations agree with the model
// and raised for manoeuvre_hold_s when their running mean says the target jumped (adaptive
// process noise, Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and
// Navigation", 2001, sec. 11.2).
// Acquisition from nothing (and after a gap_s IMU or magnetometer gap): wait for a valid iron fit,
// estimate the rate from a few consecutive phase increments (the gyro, or its clipping sign and
// range, resolves aliasing), start the filter there, declare "tracking" after lock_updates
// consistent magnetometer updates. Persistent innovation outliers mean lock was lost: re-acquire.
#include <cstdint>
#include <deque>

#include "flydar/rate_estimator/centripetal.hpp"
#include "flydar/rate_estimator/estimator.hpp"
#include "flydar/rate_estimator/iron_calibration.hpp"
#include "flydar/rate_estimator/mag_timing.hpp"
#include "flydar/rate_estimator/north_crossings.hpp"
#include "flydar/rate_estimator/timing_calibrator.hpp"

namespace flydar::rate {

struct QuadratureTrackerConfig {
  double gyro_range_rad_s = 34.906585;  // when the sample does not say (+-2000 deg/s)
  double gyro_margin = 0.02;            // gyro within this fraction of its range: not used
  double gyro_noise_rad_s = 0.005;      // gyro z noise per sample, 1 sigma
  double gyro_bias_prior = 0.02;        // gyro bias before anything is known, rad/s (1 deg/s)
  bool gyro_averaged = true;            // the gyro is the mean over the IMU interval (PX4), not a point
  double gyro_sample_hz = 0.0;          // averaged: rate of the point samples in that mean; 0 = a continuous
                                        // mean (PX4's integrator). The simulator averages 1 kHz samples.
  double gyro_bias_walk = 2e-3;         // gyro bias random walk, rad/s/sqrt(s)
  double rate_time_constant_s = 0.5;    // first-order response of the rate to its target
  double target_walk = 0.3;             // steady random walk of the target rate, rad/s/sqrt(s)
  double target_walk_manoeuvre = 10.0;  // ... while a manoeuvre is detected
  double manoeuvre_nis = 2.0;           // running mean of normalised innovations above this: manoeuvre
  double manoeuvre_hold_s = 0.1;
  double phase_noise_floor_rad = 0.002; // lower bound of the per-sample phase noise
  double timing_walk = 1e-5;            // random walk of the magnetometer timing offset, s/sqrt(s)
  double mag_latency_sd_s = 0.5e-3;     // unknown measurement-to-delivery latency of the magnetometer, 1 sigma
  double timing_max_rate_change = 5.0;  // rad/s^2: with estimate_timing, faster rate changes do not correct d
  bool estimate_timing = false;         // d is a state (observable through rate changes the gyro or the
                                        // accelerometer sees); false: a consider parameter only
  bool use_centripetal = true;          // use the accelerometer's centripetal acceleration
  double accel_range_m_s2 = 156.9;      // +-16 g: readings near it are not used
  double accel_noise_m_s2 = 0.03;       // lower bound of the centripetal measurement noise
  double centripetal_walk = 0.01;       // random walk of its offset e, m/s^2/sqrt(s)
  double tilt_walk = 0.3;               // random walk of the gravity-leak terms, m/s^2/sqrt(s) (tilt wobble)
  double gate_sigma = 6.0;              // innovations beyond this are outliers
  int max_outliers = 8;                 // consecutive magnetometer outliers: lock lost
  int lock_updates = 25;                // consistent magnetometer updates before "tracking"
  double gap_s = 1.0;                   // no IMU or magnetometer for this long: lost
  double min_spin_hz = 1.0;             // the calibrations learn only above this rate
  IronCalibrationConfig iron;
  MagTimingConfig timing;
  CentripetalConfig centripetal;
  TimingCalibratorConfig timing_calibration;
};

class QuadratureTracker final : public Estimator {
 public:
  static constexpr int kN = 8;
  explicit QuadratureTracker(const QuadratureTrackerConfig& config = {});
  Method method() const override { return Method::Own; }
  RateOutput tick(std::int64_t t_ns) override;
  void reset() override;

  const IronCalibration& iron() const { return iron_; }
  const MagTiming& timing() const { return timing_; }
  const TimingCalibrator& timing_calibration() const { return calib_; }
  const CentripetalModel& centripetal() const { return centripetal_; }
  double phase_noise_rad() const;
  double accel_noise_m_s2() const;
  // Diagnostics.
  double nis_mean() const { return nis_mean_; }
  bool manoeuvring() const { return t_ < manoeuvre_until_; }
  double state(int i) const { return x_[i]; }
  double covariance(int i, int j) const { return p_[i][j]; }

 protected:
  void add_screened(const ImuInput& s) override;

 private:
  // The rate's first-order response over dt: F's non-trivial entries (psi and w rows); kept for
  // the last dt (often the IMU period again), exp being the costliest part of a prediction.
  struct Response {
    double dt = -1.0, f01 = 0, f02 = 0, f11 = 1, f12 = 0;
  };
  const Response& response(Response& cache, double dt) const;
  // Process noise over dt at the target walk sigma (kept likewise).
  struct Noise {
    double dt = -1.0, sigma = -1.0;
    double pp = 0, pw = 0, pc = 0, ww = 0, wc = 0, cc = 0, b = 0, d = 0, e = 0, g = 0;
  };
  const TimingCalibrator::UnitOf& unit_of();
  void predict(double dt);
  // A measurement row: its N non-zero entries (every measurement here has 3 or 4), in increasing
  // state order; N fixed at compile time, so that the update's loops over them unroll.
  template <int N>
  struct Row {
    int index[N];
    double value[N];
  };
  // Scalar update: innovation z - h(x), measurement row h, variance r; the timing offset is not
  // corrected unless correct_timing_. Returns the NIS (and, if asked, the innovation variance
  // h P h' + r before the update); beyond the gate nothing changes.
  template <int N>
  double update(double innovation, const Row<N>& h, double r, double* variance = nullptr);
  void acquire(double t, double phase, double age, double age_var);
  void lose(const char* why);
  bool gyro_usable(const ImuInput& s);
  double gyro_lag(double interval) const;
  double gyro_lead() const;
  void note_innovation(double nis, double t);
  void update_gyro(double t, double interval);
  void update_centripetal(const ImuInput& s, double t);
  void update_mag(double t, double phase, const MagTiming::Estimate& when);
  void rebase_phase(double phase, double age, double age_var);

  QuadratureTrackerConfig config_;
  IronCalibration iron_;
  TimingCalibrator::UnitOf unit_;            // unit_of(): the iron fit as the calibrator takes it
  std::uint64_t unit_fits_ = ~std::uint64_t{0};  // ...built at this many fits
  MagTiming timing_;
  CentripetalModel centripetal_;
  TimingCalibrator calib_;
  static constexpr std::uint64_t kFirstRefreshFits = 16, kLastDoublingFits = 128, kRefreshFits = 1024;
  std::uint64_t next_refresh_fits_ = kFirstRefreshFits;
  NorthCrossings north_;

  bool have_t0_ = false;
  std::int64_t t0_ns_ = 0;       // time origin (seconds below are relative to it)
  double t_ = 0;                 // filter time, s
  double last_mag_t_ = -1e9;
  double last_imu_t_ = -1e9;
  bool saturated_ = false;
  double gyro_ = 0;
  std::uint64_t timing_generation_ = 0;
  double applied_offset_ = 0;       // timing offset applied to every magnetometer sample, s
  bool correct_timing_ = false;     // updates may correct d

  Response predict_response_;
  Noise noise_;
  bool running_ = false;
  State state_ = State::Initialising;
  double x_[kN] = {};
  double p_[kN][kN] = {};
  int good_updates_ = 0;
  int outliers_ = 0;
  double nis_mean_ = 1.0;
  double manoeuvre_until_ = -1.0;
  double radial_var_ = 0.0;      // running variance of |u| - 1 (phase noise estimate)
  double accel_var_ = 0.0;       // running variance of the centripetal measurement
  bool have_bias_ = false;
  int accel_surprises_ = 0;
  int accel_surprise_sign_ = 0;

  struct PhaseSample {
    double t, phase;
  };
  std::deque<PhaseSample> acq_;
};

}  // namespace flydar::rate
