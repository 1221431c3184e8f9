#pragma once
// File outputs: the IMU stream as CSV, and the truth folder (rate.csv, pose.csv, laser.csv,
// trajectory.tum in the magnetic map frame, config.yaml to reproduce the run).
//
// imu.csv   t_ns,time_usec,seq,gx,gy,gz,ax,ay,az,mx,my,mz,fields_updated,gyro_clipping,gyro_range_rad_s,
//           temperature_c,mag_sample_ns        (rad/s, m/s^2, gauss, body FRD; t_ns host clock)
// rate.csv  t_ns,rate_rad_s,rate_hz,heading_rad,rate_command_hz,throttle
// pose.csv  t_ns,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,vx_m_s,vy_m_s,vz_m_s,airborne   (world ENU)
// laser.csv index,t_ns,range_m,quality,true_range_m,beam_angle_rad,beam_heading_rad,origin_x_m,origin_y_m
// trajectory.tum  t_s x y z qx qy qz qw: the hub in the magnetic ENU frame SLAM maps in (the
//           world rotated by the declination), yaw = heading of body +x CCW from magnetic east.
#include <cstdio>
#include <string>

#include "output.hpp"

namespace flydar::sim::app {

class ImuCsvOutput : public Output {
 public:
  explicit ImuCsvOutput(const std::string& path);
  ~ImuCsvOutput() override;
  void on_imu(const ImuMeasurement& m) override;
  void finish(std::int64_t) override;
  std::string summary() const override;

 private:
  std::string path_;
  std::FILE* f_;
  std::uint64_t rows_ = 0;
};

class TruthOutput : public Output {
 public:
  // Creates the folder; writes config.yaml at once.
  TruthOutput(const std::string& dir, const std::string& config_yaml, double declination_rad);
  ~TruthOutput() override;
  void on_truth(const TruthState& s) override;
  void on_laser(const LaserSample& l) override;
  void finish(std::int64_t) override;
  std::string summary() const override;

 private:
  std::string dir_;
  double declination_;
  std::FILE* rate_ = nullptr;
  std::FILE* pose_ = nullptr;
  std::FILE* laser_ = nullptr;
  std::FILE* tum_ = nullptr;
  std::uint64_t truth_rows_ = 0, laser_rows_ = 0;
};

}  // namespace flydar::sim::app
