#pragma once
// The project's own spin-rate and heading estimator ("own").
//
// Where the paper's EKF (paper_ekf.hpp) feeds one magnetometer axis into a linear-prediction
// model, this estimator uses the two horizontal axes as the quadrature pair they are: after an
// online hard/soft-iron calibration (iron_calibration.hpp) the phase of (m_x, m_y) IS the heading
// from magnetic north. It tracks that phase with a Kalman filter on
//     x = [psi (unwrapped heading), w (rate), a (rate derivative), b (gyro bias = w - gyro)]
// with a white-jerk process model (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to
// Tracking and Navigation", 2001, sec. 6.3: the discrete Wiener process acceleration model, here
// one order higher) and two measurements:
//   - the magnetometer phase, at the sample's own instant t_m = t - age (mag_timing.hpp); its
//     variance adds w^2 var(age) to the phase noise (estimated online from the calibrated
//     circle's radial scatter), and its innovation is wrapped to (-pi, pi];
//   - the gyro z, h = w - b, whenever the gyro can be trusted: not clipped, below its range by a
//     margin, and consistent with the tracked rate (a reading below the range while the tracked
//     rate is beyond it is an inverting part, ICM-206xx style: counted "gyro_inverted").
// Steady state and manoeuvres: the jerk noise is small while the normalised innovations agree
// with the model and raised (for manoeuvre_hold_s) when their running mean says the rate is
// changing faster than the model allows (a standard adaptive-noise manoeuvre detector, ibid.
// sec. 11.2).
// Acquisition from nothing (and after a 1 s IMU or magnetometer gap): wait for a valid iron fit,
// estimate the rate from a few consecutive phase increments (the gyro sign and, when clipped,
// the gyro range resolve aliasing), start the filter there, declare "tracking" after lock_updates
// consistent magnetometer updates. Persistent innovation outliers mean lock was lost: re-acquire.
#include <cstdint>
#include <deque>

#include "flydar/rate_estimator/estimator.hpp"
#include "flydar/rate_estimator/iron_calibration.hpp"
#include "flydar/rate_estimator/mag_timing.hpp"
#include "flydar/rate_estimator/north_crossings.hpp"

namespace flydar::rate {

struct QuadratureTrackerConfig {
  double gyro_range_rad_s = 34.906585;  // when the sample does not say (+-2000 deg/s)
  double gyro_margin = 0.02;            // gyro within this fraction of its range: not used
  double gyro_noise_rad_s = 0.01;       // gyro z noise per sample, 1 sigma
  double gyro_bias_walk = 2e-3;         // gyro bias random walk, rad/s/sqrt(s)
  double jerk_psd = 0.05;               // steady-state jerk noise, rad^2/s^5
  double jerk_psd_manoeuvre = 5e3;      // while a manoeuvre is detected
  double manoeuvre_nis = 3.0;           // running mean of normalised innovations above this: manoeuvre
  double manoeuvre_hold_s = 0.25;
  double phase_noise_floor_rad = 0.002; // lower bound of the per-sample phase noise
  double gate_sigma = 6.0;              // innovations beyond this are outliers
  int max_outliers = 8;                 // consecutive outliers: lock lost
  int lock_updates = 25;                // consistent magnetometer updates before "tracking"
  double gap_s = 1.0;                   // no IMU or magnetometer for this long: lost
  double min_spin_hz = 1.0;             // the iron calibration learns only above this rate
  IronCalibrationConfig iron;
  MagTimingConfig timing;
};

class QuadratureTracker final : public Estimator {
 public:
  explicit QuadratureTracker(const QuadratureTrackerConfig& config = {});
  Method method() const override { return Method::Own; }
  RateOutput tick(std::int64_t t_ns) override;
  void reset() override;

  const IronCalibration& iron() const { return iron_; }
  const MagTiming& timing() const { return timing_; }
  double phase_noise_rad() const;
  // Diagnostics: running mean of normalised innovations; whether the jerk noise is raised.
  double nis_mean() const { return nis_mean_; }
  bool manoeuvring() const { return t_ < manoeuvre_until_; }

 protected:
  void add_screened(const ImuInput& s) override;

 private:
  void predict(double dt);
  // Scalar measurement update: z - h(x) = innovation, H (4), variance r. Returns NIS.
  double update(double innovation, const double h[4], double r);
  void acquire(double t, double phase, double age);
  void lose(const char* why);
  bool gyro_usable(const ImuInput& s);
  void note_innovation(double nis, double t);

  QuadratureTrackerConfig config_;
  IronCalibration iron_;
  MagTiming timing_;
  NorthCrossings north_;

  bool have_t0_ = false;
  std::int64_t t0_ns_ = 0;       // time origin (seconds below are relative to it)
  double t_ = 0;                 // filter time, s
  double last_mag_t_ = -1e9;
  double last_imu_t_ = -1e9;
  bool saturated_ = false;
  double gyro_ = 0;

  // Filter.
  bool running_ = false;
  State state_ = State::Initialising;
  double x_[4] = {0, 0, 0, 0};
  double p_[4][4] = {};
  int good_updates_ = 0;
  int outliers_ = 0;
  double nis_mean_ = 1.0;
  double manoeuvre_until_ = -1.0;
  double radial_var_ = 0.0;      // running variance of |u| - 1 (phase noise estimate)
  bool have_bias_ = false;

  // Acquisition: recent (instant, phase) pairs.
  struct PhaseSample {
    double t, phase;
  };
  std::deque<PhaseSample> acq_;
};

}  // namespace flydar::rate
