#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "flydar/ground/base64.hpp"
#include "flydar/ground/foxglove/messages.hpp"

namespace flydar::ground::foxglove {
using nlohmann::json;

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

json time_json(std::int64_t ns) {
  if (ns < 0) ns = 0;  // Foxglove times are unsigned
  return {{"sec", ns / 1'000'000'000}, {"nsec", ns % 1'000'000'000}};
}

json pose_json(double x, double y, double yaw) {
  return {{"position", {{"x", x}, {"y", y}, {"z", 0.0}}},
          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", std::sin(yaw / 2)}, {"w", std::cos(yaw / 2)}}}};
}

// JSON has no NaN or infinity: such values go out as 0 (the view model rejects them earlier).
double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

json counters_json(const std::vector<std::pair<std::string, std::uint64_t>>& counters) {
  json a = json::array();
  for (const auto& [name, value] : counters) a.push_back({{"name", name}, {"value", value}});
  return a;
}
}  // namespace

bool Decimator::keep(std::int64_t stamp_ns) {
  if (started_ && stamp_ns >= last_ns_ && stamp_ns < last_ns_ + period_ns_) return false;
  last_ns_ = stamp_ns;  // also restarts when time went backwards
  started_ = true;
  return true;
}

UniformScan resample_scan(const ScanSample& s) {
  UniformScan u;
  const std::size_t n = std::min<std::size_t>(s.ranges_m.size(), 16384);
  if (n == 0) return u;
  const double width = kTwoPi / static_cast<double>(n);
  u.start_angle = 0.0;
  u.end_angle = width * static_cast<double>(n - 1);
  u.ranges.assign(n, 0.0f);
  u.intensities.assign(n, 0.0f);
  for (std::size_t i = 0; i < s.ranges_m.size() && i < s.angles_rad.size(); ++i) {
    const float r = s.ranges_m[i];
    const double a = s.angles_rad[i];
    const std::uint8_t q = s.quality.empty() ? 255 : (i < s.quality.size() ? s.quality[i] : 0);
    if (q == 0 || !(r > 0) || !std::isfinite(r) || !std::isfinite(a)) continue;
    if (s.range_max_m > 0 && (r < s.range_min_m || r > s.range_max_m)) continue;
    double wrapped = std::fmod(a, kTwoPi);
    if (wrapped < 0) wrapped += kTwoPi;
    const std::size_t k = static_cast<std::size_t>(std::lround(wrapped / width)) % n;
    if (u.ranges[k] == 0.0f || r < u.ranges[k]) {
      u.ranges[k] = r;
      u.intensities[k] = static_cast<float>(q);
    }
  }
  return u;
}

std::string encode_rate(const RateSample& s) {
  return json{{"timestamp", time_json(s.stamp_ns)},
              {"seq", s.seq},
              {"rate_hz", finite_or_zero(s.rate_hz)},
              {"rate_rad_s", finite_or_zero(s.rate_rad_s)},
              {"rate_std_hz", finite_or_zero(std::sqrt(std::max(0.0, s.rate_variance)) / kTwoPi)},
              {"heading_deg", finite_or_zero(s.heading_rad * 180.0 / std::numbers::pi)},
              {"heading_valid", s.heading_valid},
              {"gyro_bias_rad_s", finite_or_zero(s.gyro_bias_rad_s)},
              {"gyro_saturated", s.gyro_saturated},
              {"state", to_string(s.state)},
              {"method", to_string(s.method)},
              {"revolution", s.revolution}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string encode_truth_rate(const TruthRateSample& s) {
  return json{{"timestamp", time_json(s.stamp_ns)},
              {"rate_hz", finite_or_zero(s.rate_hz)},
              {"heading_deg", finite_or_zero(s.heading_rad * 180.0 / std::numbers::pi)}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string encode_laser_scan(const ScanSample& s, const PoseSample* pose) {
  const UniformScan u = resample_scan(s);
  return json{{"timestamp", time_json(s.end_ns)},
              {"frame_id", kFrameId},
              {"pose", pose ? pose_json(pose->x_m, pose->y_m, pose->yaw_rad) : pose_json(0, 0, 0)},
              {"start_angle", u.start_angle},
              {"end_angle", u.end_angle},
              {"ranges", u.ranges},
              {"intensities", u.intensities}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string encode_grid(const MapSample& s) {
  const auto& m = s.map;
  const std::string_view bytes(reinterpret_cast<const char*>(m.cells.data()), m.cells.size());
  std::string out = json{{"timestamp", time_json(s.stamp_ns)},
                         {"frame_id", kFrameId},
                         {"pose", pose_json(m.origin.x_m, m.origin.y_m, m.origin.yaw_rad)},
                         {"column_count", m.width},
                         {"cell_size", {{"x", m.resolution_m}, {"y", m.resolution_m}}},
                         {"row_stride", m.width},
                         {"cell_stride", 1},
                         {"fields", json::array({{{"name", "occupancy"}, {"offset", 0}, {"type", 2}}})}}  // INT8
                        .dump(-1, ' ', false, json::error_handler_t::replace);
  // The cells (megabytes of base64) are spliced in rather than copied through a json value.
  out.pop_back();  // the closing brace
  out += ",\"data\":\"";
  out += base64_encode(bytes);
  out += "\"}";
  return out;
}

std::string encode_pose(const PoseSample& s) {
  return json{{"timestamp", time_json(s.stamp_ns)}, {"frame_id", kFrameId}, {"pose", pose_json(s.x_m, s.y_m, s.yaw_rad)}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::vector<PoseSample> thin_poses(const std::vector<PoseSample>& poses, std::size_t max_poses) {
  if (max_poses == 0 || poses.size() <= max_poses) return poses;
  // Every step-th pose, counted back from the newest so the newest is always in.
  const std::size_t step = (poses.size() + max_poses - 1) / max_poses;
  std::vector<PoseSample> out;
  out.reserve(max_poses);
  for (std::size_t i = (poses.size() - 1) % step; i < poses.size(); i += step) out.push_back(poses[i]);
  return out;
}

std::string encode_trajectory(const std::vector<PoseSample>& poses, std::int64_t stamp_ns, std::size_t max_poses) {
  // Written directly (numbers only): building thousands of small json objects costs 10x more.
  const std::int64_t t = std::max<std::int64_t>(stamp_ns, 0);
  fmt::memory_buffer out;
  auto it = fmt::appender(out);
  fmt::format_to(it, R"({{"timestamp":{{"sec":{},"nsec":{}}},"frame_id":"{}","poses":[)", t / 1'000'000'000, t % 1'000'000'000,
                 kFrameId);
  bool first = true;
  for (const auto& p : thin_poses(poses, max_poses)) {
    const double yaw = finite_or_zero(p.yaw_rad);
    fmt::format_to(it, R"({}{{"position":{{"x":{},"y":{},"z":0}},"orientation":{{"x":0,"y":0,"z":{},"w":{}}}}})",
                   first ? "" : ",", finite_or_zero(p.x_m), finite_or_zero(p.y_m), std::sin(yaw / 2), std::cos(yaw / 2));
    first = false;
  }
  fmt::format_to(it, "]}}");
  return fmt::to_string(out);
}

std::string encode_health(const HealthSample& s) {
  return json{{"timestamp", time_json(s.stamp_ns)},
              {"service", s.service},
              {"host", s.host},
              {"pid", s.pid},
              {"level", to_string(s.level)},
              {"message", s.message},
              {"uptime_s", finite_or_zero(s.uptime_s)},
              {"samples_in", s.samples_in},
              {"samples_out", s.samples_out},
              {"rejected", s.rejected},
              {"dropped", s.dropped},
              {"rejected_by_reason", counters_json(s.rejected_by_reason)},
              {"dropped_by_reason", counters_json(s.dropped_by_reason)},
              {"latency_p50_ms", finite_or_zero(s.latency_p50_ms)},
              {"latency_p99_ms", finite_or_zero(s.latency_p99_ms)},
              {"latency_max_ms", finite_or_zero(s.latency_max_ms)},
              {"cpu_percent", finite_or_zero(s.cpu_percent)},
              {"rss_mb", finite_or_zero(s.rss_mb)}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace flydar::ground::foxglove
