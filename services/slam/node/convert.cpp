#include "convert.hpp"

#include <cmath>
#include <limits>

#include "flydar/common/time.hpp"
#include "flydar/dds/convert.hpp"

namespace flydar::slam {

Scan from_msg(const msg::PlanarScan& in) {
  Scan s;
  s.stamp_ns = dds::from_msg_time(in.end_stamp());
  s.angles_rad = in.angles_rad();
  s.ranges_m = in.ranges_m();
  s.range_min_m = in.range_min_m();
  s.range_max_m = in.range_max_m() > 0.0f ? in.range_max_m() : std::numeric_limits<float>::infinity();
  const float no_return = std::isfinite(s.range_max_m) ? s.range_max_m : std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < s.ranges_m.size(); ++i) {
    const bool zero_quality = i < in.quality().size() && in.quality()[i] == 0;
    if (zero_quality || s.ranges_m[i] == 0.0f) s.ranges_m[i] = no_return;
  }
  // Point times: the message's are since start_stamp, the core's relative to stamp_ns (end_stamp).
  // A size that does not match is passed on for the core to reject as malformed.
  const double start_to_end_s = ns_to_s(dds::from_msg_time(in.end_stamp()) - dds::from_msg_time(in.start_stamp()));
  s.time_offsets_s.reserve(in.time_offsets_s().size());
  for (const float t : in.time_offsets_s()) {
    s.time_offsets_s.push_back(static_cast<float>(static_cast<double>(t) - start_to_end_s));
  }
  return s;
}

msg::Pose2DStamped to_pose_msg(const ScanResult& result, std::int64_t stamp_ns, std::uint32_t seq,
                               std::uint32_t revolution) {
  msg::Pose2DStamped m;
  m.stamp(dds::to_msg_time(stamp_ns));
  m.seq(seq);
  m.scan_revolution(revolution);
  msg::Pose2D p;
  p.x(result.pose.x);
  p.y(result.pose.y);
  p.yaw(result.pose.theta);
  m.pose(p);
  // A nominal covariance from the local matching: 2 cm, 2 cm, 0.5 degree (not estimated).
  std::array<double, 9> cov{};
  cov[0] = cov[4] = 0.02 * 0.02;
  cov[8] = std::pow(0.5 * M_PI / 180.0, 2);
  m.covariance(cov);
  m.loop_closed(result.loop_closed);
  return m;
}

msg::OccupancyGrid to_map_msg(const OccupancyMap& map, std::int64_t stamp_ns, std::uint32_t seq) {
  msg::OccupancyGrid g;
  g.stamp(dds::to_msg_time(stamp_ns));
  g.seq(seq);
  g.resolution_m(static_cast<float>(map.resolution_m));
  g.width(static_cast<std::uint32_t>(map.width));
  g.height(static_cast<std::uint32_t>(map.height));
  msg::Pose2D origin;
  origin.x(map.origin_x_m);
  origin.y(map.origin_y_m);
  origin.yaw(0.0);
  g.origin(origin);
  g.data(map.data);
  return g;
}

}  // namespace flydar::slam
