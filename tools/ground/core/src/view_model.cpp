#include "flydar/ground/view_model.hpp"

#include <algorithm>
#include <cmath>

#include "flydar/common/time.hpp"

namespace flydar::ground {

const char* to_string(EstimatorState s) {
  switch (s) {
    case EstimatorState::Initialising: return "initialising";
    case EstimatorState::Tracking: return "tracking";
    case EstimatorState::Lost: return "lost";
  }
  return "?";
}
const char* to_string(EstimatorMethod m) { return m == EstimatorMethod::Paper ? "paper" : "own"; }
const char* to_string(HealthLevel l) {
  switch (l) {
    case HealthLevel::Ok: return "ok";
    case HealthLevel::Warn: return "warn";
    case HealthLevel::Error: return "error";
  }
  return "?";
}

const char* topic_name(Topic t) {
  switch (t) {
    case Topic::Rate: return "flydar/rate";
    case Topic::Scan: return "flydar/scan";
    case Topic::Pose: return "flydar/pose";
    case Topic::Map: return "flydar/map";
    case Topic::Health: return "flydar/health";
    case Topic::TruthRate: return "flydar/truth/rate";
    case Topic::TruthPose: return "flydar/truth/pose";
  }
  return "?";
}

namespace {
bool finite(double v) { return std::isfinite(v); }
}  // namespace

GroundView::GroundView(const ViewConfig& config) : config_(config), monitors_(kTopicCount, TopicMonitor(config.link)) {}

bool GroundView::reject(Topic t, const std::string& reason) {
  ++rejected_[std::string(topic_name(t)) + ": " + reason];
  ++rejected_total_;
  return false;
}

bool GroundView::on_rate(const RateSample& s, std::int64_t arrival_ns) {
  if (!finite(s.rate_rad_s) || !finite(s.rate_hz) || !finite(s.heading_rad)) return reject(Topic::Rate, "non-finite value");
  monitor(Topic::Rate).on_sample(arrival_ns, s.stamp_ns, s.seq);
  rate_ = s;
  return true;
}

bool GroundView::on_scan(const ScanSample& s, std::int64_t arrival_ns) {
  if (s.angles_rad.size() != s.ranges_m.size() || (!s.quality.empty() && s.quality.size() != s.ranges_m.size())) {
    return reject(Topic::Scan, "array sizes differ");
  }
  if (s.end_ns < s.start_ns) return reject(Topic::Scan, "end before start");
  monitor(Topic::Scan).on_sample(arrival_ns, s.end_ns, s.seq);
  ScanInfo info;
  info.revolution = s.revolution;
  info.points = s.ranges_m.size();
  for (std::size_t i = 0; i < s.ranges_m.size(); ++i) {
    const bool has_quality = s.quality.empty() || s.quality[i] > 0;
    if (has_quality && s.ranges_m[i] > 0 && std::isfinite(s.ranges_m[i]) && std::isfinite(s.angles_rad[i])) ++info.returns;
  }
  info.duration_s = ns_to_s(s.end_ns - s.start_ns);
  scan_ = info;
  ++scans_;
  scan_points_total_ += info.points;
  return true;
}

bool GroundView::on_pose(const PoseSample& s, std::int64_t arrival_ns) {
  if (!finite(s.x_m) || !finite(s.y_m) || !finite(s.yaw_rad)) return reject(Topic::Pose, "non-finite pose");
  monitor(Topic::Pose).on_sample(arrival_ns, s.stamp_ns, s.seq);
  if (pose_) path_length_m_ += std::hypot(s.x_m - pose_->x_m, s.y_m - pose_->y_m);
  pose_ = s;
  ++poses_;
  if (s.loop_closed) ++loop_closures_;
  trajectory_.push_back(s);
  if (trajectory_.size() > config_.trajectory_max_poses) {
    // Forget the oldest in blocks of a tenth, so a full trajectory is not shifted on every pose.
    const std::size_t excess =
        std::min(trajectory_.size(), trajectory_.size() - config_.trajectory_max_poses + config_.trajectory_max_poses / 10);
    trajectory_.erase(trajectory_.begin(), trajectory_.begin() + static_cast<std::ptrdiff_t>(excess));
    forgotten_ += excess;
  }
  return true;
}

bool GroundView::on_map(MapSample s, std::int64_t arrival_ns) {
  const auto& m = s.map;
  if (m.width <= 0 || m.height <= 0) return reject(Topic::Map, "empty grid");
  if (!(m.resolution_m > 0) || !finite(m.resolution_m)) return reject(Topic::Map, "bad resolution");
  if (m.cells.size() != std::size_t(m.width) * std::size_t(m.height)) return reject(Topic::Map, "cell count != width x height");
  if (!finite(m.origin.x_m) || !finite(m.origin.y_m) || !finite(m.origin.yaw_rad)) return reject(Topic::Map, "non-finite origin");
  monitor(Topic::Map).on_sample(arrival_ns, s.stamp_ns, s.seq);
  MapInfo info;
  info.seq = s.seq;
  info.stamp_ns = s.stamp_ns;
  info.width = m.width;
  info.height = m.height;
  info.resolution_m = m.resolution_m;
  for (const auto c : m.cells) {
    if (c >= 0) ++info.known_cells;
    if (c >= 65) ++info.occupied_cells;
  }
  info.known_area_m2 = static_cast<double>(info.known_cells) * m.resolution_m * m.resolution_m;
  map_info_ = info;
  map_ = std::move(s);
  return true;
}

bool GroundView::on_health(const HealthSample& s, std::int64_t arrival_ns) {
  if (s.service.empty()) return reject(Topic::Health, "no service name");
  monitor(Topic::Health).on_sample(arrival_ns, s.stamp_ns, std::nullopt);
  services_[s.service] = {s, arrival_ns};
  return true;
}

bool GroundView::on_truth_rate(const TruthRateSample& s, std::int64_t arrival_ns) {
  if (!finite(s.rate_hz) || !finite(s.heading_rad)) return reject(Topic::TruthRate, "non-finite value");
  monitor(Topic::TruthRate).on_sample(arrival_ns, s.stamp_ns, std::nullopt);
  truth_rate_ = s;
  return true;
}

bool GroundView::on_truth_pose(const TruthPoseSample& s, std::int64_t arrival_ns) {
  if (!finite(s.x_m) || !finite(s.y_m) || !finite(s.yaw_rad)) return reject(Topic::TruthPose, "non-finite value");
  monitor(Topic::TruthPose).on_sample(arrival_ns, s.stamp_ns, std::nullopt);
  truth_pose_ = s;
  return true;
}

GroundState GroundView::state(std::int64_t now_ns) const {
  GroundState st;
  st.now_ns = now_ns;
  for (std::size_t i = 0; i < monitors_.size(); ++i) st.topics[i] = monitors_[i].summary(now_ns);
  st.rate = rate_;
  st.truth_rate = truth_rate_;
  st.scan = scan_;
  st.scan_points_mean = scans_ ? static_cast<double>(scan_points_total_) / static_cast<double>(scans_) : 0.0;
  st.pose = pose_;
  st.truth_pose = truth_pose_;
  st.poses = poses_;
  st.loop_closures = loop_closures_;
  st.path_length_m = path_length_m_;
  if (map_) st.map = map_info_;
  for (const auto& [name, e] : services_) {
    ServiceView v;
    v.last = e.last;
    v.age_s = ns_to_s(now_ns - e.arrival_ns);
    v.stale = v.age_s > config_.stale_after_s;
    if (v.stale) ++st.stale_services;
    st.services.push_back(std::move(v));
  }
  st.rejected = rejected_;
  st.rejected_total = rejected_total_;
  return st;
}

}  // namespace flydar::ground
