#pragma once
// The paper's estimator, implemented as published: Tan et al., "Flydar: Magnetometer-based High
// Angular Rate Estimation during Gyro Saturation for SLAM", ICRA 2020, Sections II-C and II-D
// (eqs. 6-19), itself extending the single-sinusoid frequency EKF of its reference [13].
//
//   state    x = [w_bias, y_k, y_{k-1}]                         (eq. 14)
//   control  u = saturated gyro z, rad/s                        (eq. 15)
//   model    x_{k+1} = [x1, 2 cos((u + x1) Ts) x2 - x3, x2]     (eq. 16, the linear predictor of a
//                                                                sinusoid, eq. 12-13)
//   measure  z_k = x2: normalised magnetometer x, m_x / |m|     (eq. 17)
//   rate     w_h = u + x1                                       (eq. 8: w_bias = w_h - w_gyro)
//
// Sign of the rate: the paper's eq. 18 prints w_h = u - x1, which contradicts its own eq. 8 and
// eq. 16 (where the predictor's frequency is u + x1). This implementation uses u + x1 throughout.
//
// The EKF runs at a fixed period Ts (one tick). Each tick uses the newest magnetometer sample,
// extrapolated to the tick instant by the polar extrapolation of eq. 19,
//   z_k = z_{k-1} cos(theta_{k-1} + w_h (t_k - t_{k-1})) / cos(theta_{k-1}),
// where theta_{k-1} = atan2(-m_y, m_x) is the phase of that sample (heading convention of
// types.hpp; both axes are used only for this phase) and t_{k-1} the time of the IMU message that
// carried it. Since z_{k-1} / cos(theta_{k-1}) is the normalised horizontal magnitude r, the
// equation is evaluated as r cos(theta + w_h dt) when |cos theta| < cos_floor, which removes the
// singularity without changing the value.
//
// The paper's model (eq. 6) takes the magnetometer as calibrated: m_x swings about zero. A
// magnetometer with hard iron (or motor interference) swings about an offset, which breaks the
// linear predictor (eq. 12 holds only for a zero-mean sinusoid). With centre_magnetometer (the
// default) the mean of m_x and m_y over the last revolution (at the current rate estimate, the
// gyro's before the EKF runs; at most centre_time_s) is removed first (revolution_mean.hpp): the
// minimal calibration the paper assumes, and the one deviation from it; set it false for the
// literal method on raw data. (An exponential running mean, used before, leaves a ripple at the
// spin frequency and carries the reading at rest into the spin-up: steady std 2.5x larger.)
//
// At a (re)start y_{k-1} is the sinusoid one tick before y_k by eq. 19, extrapolated with the
// gyro and the bias (the paper does not say how the EKF starts).
//
// Beyond the paper (which does not say): it starts once the gyro reads more than start_rate_hz (at
// rest the magnetometer does not swing and the predictor's frequency is unobservable: started
// there, it wanders off and may lock onto a wrong rate), with w_bias = initial_bias_rad_s; declares
// itself lost after gap_s without IMU or magnetometer data and restarts its sinusoid states (keeping
// the bias) when data returns; its heading output is the extrapolated raw magnetometer phase.
#include "flydar/rate_estimator/estimator.hpp"
#include "flydar/rate_estimator/north_crossings.hpp"
#include "flydar/rate_estimator/revolution_mean.hpp"

namespace flydar::rate {

struct PaperEkfConfig {
  double tick_hz = 200.0;            // EKF rate 1/Ts; the tick driver must tick at this rate
  // Tuned on the rig scenario (bench-rate-accuracy --config; the paper gives no values): the
  // quiet choice, paper-class in steady state (0.0037 Hz). A 10x smaller r (or larger q_bias)
  // follows the steps beyond the gyro's range faster, for the best overall RMS (0.020 against
  // 0.028 Hz), at 2.7x the steady error (README "The paper's EKF on the rig").
  double q_bias = 3e-5;              // process noise of w_bias per tick, (rad/s)^2
  double q_y = 1e-9;                 // process noise of y_k per tick (normalised field)^2
  double r = 1e-4;                   // variance of the normalised magnetometer x
  double initial_bias_rad_s = 0.0;
  double initial_bias_var = 1.0;     // (rad/s)^2
  double gap_s = 1.0;                // no IMU or magnetometer for this long: lost
  double lock_s = 1.0;               // initialising for this long after a (re)start
  double cos_floor = 0.05;           // see eq. 19 above
  bool centre_magnetometer = true;   // remove the mean of m_x, m_y over the last revolution
  double start_rate_hz = 1.0;        // the EKF starts when the gyro reads more than this
  double centre_time_s = 2.0;        // the longest centring window (a revolution slower than 0.5 Hz)
};

class PaperEkf final : public Estimator {
 public:
  explicit PaperEkf(const PaperEkfConfig& config = {});
  Method method() const override { return Method::Paper; }
  RateOutput tick(std::int64_t t_ns) override;
  void reset() override;

  // The EKF state [w_bias, y_k, y_{k-1}] (for tests and the Fig. 8-like plot).
  double state(int i) const { return x_[i]; }
  // The measurement used by the latest tick (eq. 19).
  double last_measurement() const { return z_; }

 protected:
  void add_screened(const ImuInput& s) override;

 private:
  void restart(double z, double z_previous);

  PaperEkfConfig config_;
  double ts_;
  // Newest inputs.
  bool have_imu_ = false, have_mag_ = false;
  std::int64_t imu_t_ns_ = 0, mag_t_ns_ = 0;
  double u_ = 0;
  double mag_xn_ = 0, mag_r_ = 0, mag_theta_ = 0;
  bool saturated_ = false;
  bool spinning_ = false;            // the gyro has read more than start_rate_hz
  RevolutionMean centre_;
  // Filter.
  bool running_ = false;
  std::int64_t start_ns_ = 0;
  double x_[3] = {0, 0, 0};
  double p_[3][3] = {};
  double z_ = 0;
  double rate_ = 0;
  NorthCrossings north_;
};

}  // namespace flydar::rate
