#include "file_outputs.hpp"

#include <spdlog/spdlog.h>

#include <cinttypes>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace flydar::sim::app {
namespace {

std::FILE* create(const std::string& path, const char* header) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error(path + ": cannot be created");
  std::setvbuf(f, nullptr, _IOFBF, 1 << 18);
  std::fputs(header, f);
  return f;
}

void close(std::FILE*& f, const std::string& what) {
  if (f && std::fclose(f) != 0) spdlog::error("{}: write failed", what);
  f = nullptr;
}

}  // namespace

ImuCsvOutput::ImuCsvOutput(const std::string& path)
    : path_(path),
      f_(create(path, "t_ns,time_usec,seq,gx,gy,gz,ax,ay,az,mx,my,mz,fields_updated,gyro_clipping,gyro_range_rad_s,"
                      "temperature_c,mag_sample_ns\n")) {}

ImuCsvOutput::~ImuCsvOutput() { close(f_, path_); }

void ImuCsvOutput::on_imu(const ImuMeasurement& m) {
  std::fprintf(f_, "%" PRId64 ",%" PRIu64 ",%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u,%.9g,%.3f,%" PRId64 "\n",
               m.t_ns, m.time_usec, m.seq, m.gyro_rad_s.x(), m.gyro_rad_s.y(), m.gyro_rad_s.z(), m.accel_m_s2.x(),
               m.accel_m_s2.y(), m.accel_m_s2.z(), m.mag_gauss.x(), m.mag_gauss.y(), m.mag_gauss.z(),
               static_cast<unsigned>(m.fields_updated), static_cast<unsigned>(m.gyro_clipping), m.gyro_range_rad_s,
               static_cast<double>(m.temperature_c), m.mag_sample_ns);
  ++rows_;
}

void ImuCsvOutput::finish(std::int64_t) { close(f_, path_); }

std::string ImuCsvOutput::summary() const { return "imu csv: " + std::to_string(rows_) + " rows to " + path_; }

TruthOutput::TruthOutput(const std::string& dir, const std::string& config_yaml, double declination_rad)
    : dir_(dir), declination_(declination_rad) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create the truth folder: " + ec.message());
  std::ofstream(dir + "/config.yaml") << config_yaml;
  rate_ = create(dir + "/rate.csv", "t_ns,rate_rad_s,rate_hz,heading_rad,rate_command_hz,throttle\n");
  pose_ = create(dir + "/pose.csv", "t_ns,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,vx_m_s,vy_m_s,vz_m_s,airborne\n");
  laser_ = create(dir + "/laser.csv",
                  "index,t_ns,range_m,quality,true_range_m,beam_angle_rad,beam_heading_rad,origin_x_m,origin_y_m\n");
  tum_ = create(dir + "/trajectory.tum", "# t_s x y z qx qy qz qw (hub, magnetic ENU frame)\n");
}

TruthOutput::~TruthOutput() { finish(0); }

void TruthOutput::on_truth(const TruthState& s) {
  std::fprintf(rate_, "%" PRId64 ",%.12g,%.12g,%.12g,%.9g,%.6g\n", s.t_ns, s.rate_rad_s, s.rate_hz, s.heading_rad,
               s.rate_command_hz, s.throttle);
  std::fprintf(pose_, "%" PRId64 ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%d\n", s.t_ns, s.position_m.x(),
               s.position_m.y(), s.position_m.z(), s.roll_rad, s.pitch_rad, s.yaw_rad, s.velocity_m_s.x(),
               s.velocity_m_s.y(), s.velocity_m_s.z(), s.airborne ? 1 : 0);
  // World (geographic ENU) -> magnetic ENU: rotate by +declination about z.
  const double c = std::cos(declination_), sn = std::sin(declination_);
  const double x = c * s.position_m.x() - sn * s.position_m.y();
  const double y = sn * s.position_m.x() + c * s.position_m.y();
  const double yaw = s.yaw_rad + declination_;
  std::fprintf(tum_, "%" PRId64 ".%09" PRId64 " %.9g %.9g %.9g 0 0 %.9g %.9g\n", s.t_ns / 1'000'000'000,
               s.t_ns % 1'000'000'000, x, y, s.position_m.z(), std::sin(yaw / 2), std::cos(yaw / 2));
  ++truth_rows_;
}

void TruthOutput::on_laser(const LaserSample& l) {
  std::fprintf(laser_, "%" PRIu64 ",%" PRId64 ",%.6g,%u,%.6g,%.9g,%.9g,%.6g,%.6g\n", l.index, l.t_ns,
               static_cast<double>(l.range_m), static_cast<unsigned>(l.quality), static_cast<double>(l.true_range_m),
               l.beam_angle_rad, l.beam_heading_rad, l.origin_m.x(), l.origin_m.y());
  ++laser_rows_;
}

void TruthOutput::finish(std::int64_t) {
  close(rate_, dir_ + "/rate.csv");
  close(pose_, dir_ + "/pose.csv");
  close(laser_, dir_ + "/laser.csv");
  close(tum_, dir_ + "/trajectory.tum");
}

std::string TruthOutput::summary() const {
  return "truth: " + std::to_string(truth_rows_) + " states, " + std::to_string(laser_rows_) + " laser samples to " + dir_;
}

}  // namespace flydar::sim::app
