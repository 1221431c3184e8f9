#include "convert.hpp"

#include "flydar/dds/convert.hpp"

namespace flydar::scan {

RateSample from_msg(const msg::RateEstimate& m) {
  RateSample r;
  r.t_ns = dds::from_msg_time(m.stamp());
  r.seq = m.seq();
  switch (m.state()) {
    case msg::ESTIMATOR_TRACKING: r.state = RateState::Tracking; break;
    case msg::ESTIMATOR_LOST: r.state = RateState::Lost; break;
    default: r.state = RateState::Initialising; break;
  }
  r.rate_rad_s = m.rate_rad_s();
  r.heading_rad = m.heading_rad();
  r.heading_valid = m.heading_valid();
  return r;
}

LaserBlock from_msg(const msg::RangeBatch& m) {
  LaserBlock b;
  b.first_ns = dds::from_msg_time(m.first_stamp());
  b.first_index = m.first_index();
  b.sample_period_s = m.sample_period_s();
  b.ranges_m = m.ranges_m();
  b.quality = m.quality();
  b.time_offsets_s = m.time_offsets_s();
  return b;
}

msg::PlanarScan to_msg(const Scan& s, std::uint32_t seq) {
  msg::PlanarScan m;
  m.start_stamp(dds::to_msg_time(s.start_ns));
  m.end_stamp(dds::to_msg_time(s.end_ns));
  m.revolution(s.revolution);
  m.seq(seq);
  m.angle_mode(s.angle_mode == AngleMode::Paper ? msg::SCAN_ANGLE_PAPER : msg::SCAN_ANGLE_PER_SAMPLE);
  m.angles_rad(s.angles_rad);
  m.ranges_m(s.ranges_m);
  m.time_offsets_s(s.time_offsets_s);
  m.quality(s.quality);
  m.mean_rate_rad_s(s.mean_rate_rad_s);
  m.angular_resolution_rad(s.angular_resolution_rad);
  m.range_min_m(s.range_min_m);
  m.range_max_m(s.range_max_m);
  return m;
}

}  // namespace flydar::scan
