#pragma once
// Spin rate from the accelerometer's centripetal acceleration.
//
// An IMU mounted at r (body x/y, from the spin axis) feels a_xy = -w^2 r + (dw/dt) J r + b + g_xy:
// centripetal, tangential, accelerometer bias, and gravity leaking through any tilt of the spin
// axis. Its component towards the axis, z = (b - a_xy) . r/|r| = w^2 |r| + noise, measures the
// rate directly at the IMU rate, whatever the gyro does beyond its range (the idea behind the
// accelerometer-array rate estimators of monocopters, e.g. the paper's reference [10]: Tergu et
// al.; here one accelerometer at an unknown offset, calibrated online).
// Calibration: while the gyro is trusted, per-axis least squares of a_k = -r_k w^2 + b_k on w^2
// (exponential forgetting); valid once w^2 has spread enough to separate r from b and |r| is not
// negligible.
#include <cstdint>

namespace flydar::rate {

struct CentripetalConfig {
  double memory_samples = 20000;  // forgetting time constant of the calibration, IMU samples
  double min_radius_m = 0.005;    // closer to the axis than this: too little signal
  double min_spread_rad2_s2 = 150;// std of w^2 over the calibration data (about 2 Hz around 5 Hz)
  int min_samples = 100;
};

class CentripetalModel {
 public:
  explicit CentripetalModel(const CentripetalConfig& config = {});
  // One sample with a trusted rate w (rad/s).
  void learn(double w, double ax, double ay);
  bool valid() const { return valid_; }
  double radius_m() const { return radius_; }
  double offset_x_m() const { return rx_; }
  double offset_y_m() const { return ry_; }
  // z = (b - a) . r_hat, about w^2 |r| (valid() only).
  double project(double ax, double ay) const;
  void reset();

 private:
  void solve();
  CentripetalConfig config_;
  double lambda_;
  double n_ = 0, sx_ = 0, sxx_ = 0, sy_[2] = {0, 0}, sxy_[2] = {0, 0};
  std::uint64_t count_ = 0;
  bool valid_ = false;
  double rx_ = 0, ry_ = 0, bx_ = 0, by_ = 0, radius_ = 0;
};

}  // namespace flydar::rate
