#include "convert.hpp"

#include <limits>

#include "flydar/dds/convert.hpp"

namespace flydar::ground {
namespace {
std::int64_t ns(const msg::Time& t) { return dds::from_msg_time(t); }

std::vector<std::pair<std::string, std::uint64_t>> counters(const std::vector<msg::Counter>& in) {
  std::vector<std::pair<std::string, std::uint64_t>> out;
  out.reserve(in.size());
  for (const auto& c : in) out.emplace_back(c.name().to_string(), c.value());
  return out;
}

EstimatorState state_of(msg::EstimatorState s) {
  switch (s) {
    case msg::ESTIMATOR_TRACKING: return EstimatorState::Tracking;
    case msg::ESTIMATOR_LOST: return EstimatorState::Lost;
    default: return EstimatorState::Initialising;
  }
}

HealthLevel level_of(msg::HealthLevel l) {
  switch (l) {
    case msg::HEALTH_OK: return HealthLevel::Ok;
    case msg::HEALTH_WARN: return HealthLevel::Warn;
    default: return HealthLevel::Error;  // HEALTH_ERROR and anything unknown
  }
}
}  // namespace

RateSample from_msg(const msg::RateEstimate& m) {
  RateSample s;
  s.stamp_ns = ns(m.stamp());
  s.seq = m.seq();
  s.method = m.method() == msg::ESTIMATOR_METHOD_PAPER ? EstimatorMethod::Paper : EstimatorMethod::Own;
  s.state = state_of(m.state());
  s.rate_rad_s = m.rate_rad_s();
  s.rate_hz = m.rate_hz();
  s.heading_rad = m.heading_rad();
  s.heading_valid = m.heading_valid();
  s.gyro_bias_rad_s = m.gyro_bias_rad_s();
  s.rate_variance = m.rate_variance();
  s.gyro_saturated = m.gyro_saturated();
  s.revolution = m.revolution();
  return s;
}

ScanSample from_msg(const msg::PlanarScan& m) {
  ScanSample s;
  s.start_ns = ns(m.start_stamp());
  s.end_ns = ns(m.end_stamp());
  s.revolution = m.revolution();
  s.seq = m.seq();
  s.angles_rad = m.angles_rad();
  s.ranges_m = m.ranges_m();
  s.quality = m.quality();
  s.mean_rate_rad_s = m.mean_rate_rad_s();
  s.range_min_m = m.range_min_m();
  s.range_max_m = m.range_max_m();
  return s;
}

PoseSample from_msg(const msg::Pose2DStamped& m) {
  PoseSample s;
  s.stamp_ns = ns(m.stamp());
  s.seq = m.seq();
  s.scan_revolution = m.scan_revolution();
  s.x_m = m.pose().x();
  s.y_m = m.pose().y();
  s.yaw_rad = m.pose().yaw();
  s.covariance = m.covariance();
  s.loop_closed = m.loop_closed();
  return s;
}

MapSample from_msg(const msg::OccupancyGrid& m) {
  MapSample s;
  s.stamp_ns = ns(m.stamp());
  s.seq = m.seq();
  constexpr auto kMax = static_cast<std::uint32_t>(std::numeric_limits<int>::max());
  s.map.width = m.width() <= kMax ? static_cast<int>(m.width()) : 0;    // 0: rejected by the core
  s.map.height = m.height() <= kMax ? static_cast<int>(m.height()) : 0;
  s.map.resolution_m = m.resolution_m();
  s.map.origin = {m.origin().x(), m.origin().y(), m.origin().yaw()};
  s.map.cells = m.data();
  return s;
}

HealthSample from_msg(const msg::Health& m) {
  HealthSample s;
  s.service = m.service().to_string();
  s.stamp_ns = ns(m.stamp());
  s.host = m.host().to_string();
  s.pid = m.pid();
  s.level = level_of(m.level());
  s.message = m.message().to_string();
  s.uptime_s = m.uptime_s();
  s.samples_in = m.samples_in();
  s.samples_out = m.samples_out();
  s.rejected = m.rejected();
  s.dropped = m.dropped();
  s.rejected_by_reason = counters(m.rejected_by_reason());
  s.dropped_by_reason = counters(m.dropped_by_reason());
  s.latency_p50_ms = m.latency_p50_ms();
  s.latency_p99_ms = m.latency_p99_ms();
  s.latency_max_ms = m.latency_max_ms();
  s.cpu_percent = m.cpu_percent();
  s.rss_mb = m.rss_mb();
  return s;
}

TruthRateSample from_msg(const msg::TruthRate& m) { return {ns(m.stamp()), m.rate_hz(), m.heading_rad()}; }

TruthPoseSample from_msg(const msg::TruthPose& m) {
  return {ns(m.stamp()), m.position_m().x(), m.position_m().y(), m.position_m().z(), m.yaw_rad()};
}

}  // namespace flydar::ground
