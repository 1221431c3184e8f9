#include "convert.hpp"

#include "flydar/dds/convert.hpp"

namespace flydar::imu {
namespace {
msg::Vector3 vec(const Vec3& v) {
  msg::Vector3 m;
  m.x(v.x);
  m.y(v.y);
  m.z(v.z);
  return m;
}
msg::ImuSource source(Source s) {
  switch (s) {
    case Source::HighresImu: return msg::IMU_SOURCE_HIGHRES_IMU;
    case Source::ScaledImu: return msg::IMU_SOURCE_SCALED_IMU;
    case Source::RawImu: return msg::IMU_SOURCE_RAW_IMU;
    case Source::Simulator: return msg::IMU_SOURCE_SIMULATOR;
  }
  return msg::IMU_SOURCE_HIGHRES_IMU;
}
}  // namespace

msg::ImuSample to_msg(const ImuSample& s) {
  msg::ImuSample m;
  m.stamp(dds::to_msg_time(s.stamp_ns));
  m.device_time_us(s.device_time_us);
  m.seq(s.seq);
  m.link_seq(s.link_seq);
  m.source(source(s.source));
  m.gyro(vec(s.gyro));
  m.accel(vec(s.accel));
  m.mag(vec(s.mag));
  m.fresh(s.fresh);
  m.gyro_clipping(s.gyro_clipping);
  m.gyro_range_rad_s(s.gyro_range_rad_s);
  m.temperature_c(s.temperature_c);
  return m;
}

}  // namespace flydar::imu
