#include "convert.hpp"

#include "flydar/dds/convert.hpp"

namespace flydar::sim::app {
namespace {
msg::Vector3 vec(const Eigen::Vector3d& v) {
  msg::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}
}  // namespace

msg::ImuSample to_imu_sample(const ImuMeasurement& m) {
  msg::ImuSample s;
  s.stamp(dds::to_msg_time(m.t_ns));
  s.device_time_us(m.time_usec);
  s.seq(m.seq);
  s.link_seq(0);
  s.source(msg::IMU_SOURCE_SIMULATOR);
  s.gyro(vec(m.gyro_rad_s));
  s.accel(vec(m.accel_m_s2));
  s.mag(vec(m.mag_gauss));
  s.fresh(static_cast<std::uint16_t>(m.fields_updated & 0x01FF));
  s.gyro_clipping(m.gyro_clipping);
  s.gyro_range_rad_s(m.gyro_range_rad_s);
  s.temperature_c(m.temperature_c);
  return s;
}

msg::TruthRate to_truth_rate(const TruthState& t) {
  msg::TruthRate r;
  r.stamp(dds::to_msg_time(t.t_ns));
  r.rate_rad_s(t.rate_rad_s);
  r.rate_hz(t.rate_hz);
  r.heading_rad(t.heading_rad);
  r.rate_command_hz(t.rate_command_hz);
  return r;
}

msg::TruthPose to_truth_pose(const TruthState& t) {
  msg::TruthPose p;
  p.stamp(dds::to_msg_time(t.t_ns));
  p.position_m(vec(t.position_m));
  p.roll_rad(t.roll_rad);
  p.pitch_rad(t.pitch_rad);
  p.yaw_rad(t.yaw_rad);
  return p;
}

LaserBatcher::LaserBatcher(std::size_t size, double sample_period_s, float range_min_m, float range_max_m)
    : size_(size), period_s_(sample_period_s), range_min_(range_min_m), range_max_(range_max_m) {
  pending_.reserve(size);
}

bool LaserBatcher::add(const LaserSample& s) {
  bool done = false;
  // A gap in the indices (the laser stream restarted) closes the current batch first.
  if (!pending_.empty() && s.index != pending_.back().index + 1) {
    complete();
    done = true;
  }
  pending_.push_back(s);
  if (!done && pending_.size() >= size_) {
    complete();
    done = true;
  }
  return done;
}

bool LaserBatcher::flush() {
  if (pending_.empty()) return false;
  complete();
  return true;
}

void LaserBatcher::complete() {
  std::vector<LaserSample> take;
  take.swap(pending_);
  pending_.reserve(size_);
  batch_ = msg::RangeBatch();
  truth_ = msg::TruthLaser();
  batch_.first_stamp(dds::to_msg_time(take.front().t_ns));
  batch_.first_index(take.front().index);
  batch_.seq(seq_++);
  batch_.sample_period_s(period_s_);
  batch_.range_min_m(range_min_);
  batch_.range_max_m(range_max_);
  truth_.first_stamp(batch_.first_stamp());
  truth_.first_index(take.front().index);
  truth_.sample_period_s(period_s_);
  for (const auto& s : take) {
    batch_.ranges_m().push_back(s.quality ? s.range_m : 0.0f);
    batch_.quality().push_back(s.quality);
    truth_.beam_angle_rad().push_back(static_cast<float>(s.beam_angle_rad));
    truth_.true_range_m().push_back(s.true_range_m);
  }
}

}  // namespace flydar::sim::app
