#include "convert.hpp"

#include "flydar/common/frames.hpp"
#include "flydar/dds/convert.hpp"

namespace flydar::rate {

ImuInput from_msg(const msg::ImuSample& m) {
  ImuInput in;
  in.t_ns = dds::from_msg_time(m.stamp());
  in.gyro_z_rad_s = m.gyro().z();
  in.accel_x = m.accel().x();
  in.accel_y = m.accel().y();
  in.accel_z = m.accel().z();
  in.mag_x = m.mag().x();
  in.mag_y = m.mag().y();
  in.mag_z = m.mag().z();
  in.gyro_fresh = (m.fresh() & msg::IMU_FRESH_GYRO) != 0;
  in.accel_fresh = (m.fresh() & msg::IMU_FRESH_ACCEL) != 0;
  in.mag_fresh = (m.fresh() & msg::IMU_FRESH_MAG) != 0;
  in.gyro_clipped = (m.gyro_clipping() & msg::IMU_CLIP_Z) != 0;
  in.gyro_range_rad_s = m.gyro_range_rad_s();
  return in;
}

msg::RateEstimate to_msg(const RateOutput& o, std::uint32_t seq) {
  msg::RateEstimate m;
  m.stamp(dds::to_msg_time(o.t_ns));
  m.seq(seq);
  m.method(o.method == Method::Paper ? msg::ESTIMATOR_METHOD_PAPER : msg::ESTIMATOR_METHOD_OWN);
  switch (o.state) {
    case State::Initialising: m.state(msg::ESTIMATOR_INITIALISING); break;
    case State::Tracking: m.state(msg::ESTIMATOR_TRACKING); break;
    case State::Lost: m.state(msg::ESTIMATOR_LOST); break;
  }
  m.rate_rad_s(o.rate_rad_s);
  m.rate_hz(rad_s_to_hz(o.rate_rad_s));
  m.heading_rad(o.heading_rad);
  m.heading_valid(o.heading_valid);
  m.gyro_bias_rad_s(o.gyro_bias_rad_s);
  m.rate_variance(o.rate_variance);
  m.heading_variance(o.heading_variance);
  m.gyro_saturated(o.gyro_saturated);
  m.revolution(o.revolution);
  return m;
}

}  // namespace flydar::rate
