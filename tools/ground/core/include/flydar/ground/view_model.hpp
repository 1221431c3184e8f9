#pragma once
// The ground station's view of the system: fed every received sample with its arrival time, it
// keeps the latest values, per-topic link statistics (link_stats.hpp), the trajectory, the latest
// map and every service's latest Health, and answers state(now) for the terminal view and the
// status line. Samples that make no sense (NaN, inconsistent sizes, bad map geometry) are rejected
// and counted by reason, never stored. Single-threaded: the node serialises the calls; it reads
// no clock (arrival and "now" times are arguments).
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flydar/ground/config.hpp"
#include "flydar/ground/link_stats.hpp"
#include "flydar/ground/samples.hpp"

namespace flydar::ground {

enum class Topic { Rate, Scan, Pose, Map, Health, TruthRate, TruthPose };
constexpr int kTopicCount = 7;
const char* topic_name(Topic t);   // "flydar/rate", ...

struct ServiceView {
  HealthSample last;
  double age_s = 0.0;       // since its last Health arrived
  bool stale = false;       // age_s > stale_after_s
};

struct MapInfo {
  std::uint32_t seq = 0;
  std::int64_t stamp_ns = 0;
  int width = 0, height = 0;
  double resolution_m = 0.0;
  std::size_t known_cells = 0;     // not -1
  std::size_t occupied_cells = 0;  // >= 65
  double known_area_m2 = 0.0;
};

struct ScanInfo {
  std::uint32_t revolution = 0;
  std::size_t points = 0;
  std::size_t returns = 0;         // points with a range (quality > 0 and range > 0)
  double duration_s = 0.0;         // end - start
};

struct GroundState {
  std::int64_t now_ns = 0;
  std::array<TopicSummary, kTopicCount> topics;
  std::optional<RateSample> rate;
  std::optional<TruthRateSample> truth_rate;
  std::optional<ScanInfo> scan;
  double scan_points_mean = 0.0;   // over the scans received
  std::optional<PoseSample> pose;
  std::optional<TruthPoseSample> truth_pose;
  std::uint64_t poses = 0;
  std::uint64_t loop_closures = 0;
  double path_length_m = 0.0;
  std::optional<MapInfo> map;
  std::vector<ServiceView> services;  // by service name
  std::size_t stale_services = 0;
  std::map<std::string, std::uint64_t> rejected;  // "topic: reason" -> count
  std::uint64_t rejected_total = 0;
  const TopicSummary& topic(Topic t) const { return topics[static_cast<std::size_t>(t)]; }
};

class GroundView {
 public:
  explicit GroundView(const ViewConfig& config = {});

  // Each returns false (and counts the reason) for a sample it rejects.
  bool on_rate(const RateSample& s, std::int64_t arrival_ns);
  bool on_scan(const ScanSample& s, std::int64_t arrival_ns);
  bool on_pose(const PoseSample& s, std::int64_t arrival_ns);
  bool on_map(MapSample s, std::int64_t arrival_ns);
  bool on_health(const HealthSample& s, std::int64_t arrival_ns);
  bool on_truth_rate(const TruthRateSample& s, std::int64_t arrival_ns);
  bool on_truth_pose(const TruthPoseSample& s, std::int64_t arrival_ns);

  GroundState state(std::int64_t now_ns) const;
  const std::vector<PoseSample>& trajectory() const { return trajectory_; }
  std::uint64_t trajectory_forgotten() const { return forgotten_; }
  const std::optional<MapSample>& map() const { return map_; }
  const std::optional<PoseSample>& pose() const { return pose_; }

 private:
  bool reject(Topic t, const std::string& reason);
  TopicMonitor& monitor(Topic t) { return monitors_[static_cast<std::size_t>(t)]; }

  ViewConfig config_;
  std::vector<TopicMonitor> monitors_;
  std::optional<RateSample> rate_;
  std::optional<TruthRateSample> truth_rate_;
  std::optional<ScanInfo> scan_;
  std::uint64_t scan_points_total_ = 0;
  std::uint64_t scans_ = 0;
  std::optional<PoseSample> pose_;
  std::optional<TruthPoseSample> truth_pose_;
  std::vector<PoseSample> trajectory_;
  std::uint64_t forgotten_ = 0;
  std::uint64_t poses_ = 0;
  std::uint64_t loop_closures_ = 0;
  double path_length_m_ = 0.0;
  std::optional<MapSample> map_;
  MapInfo map_info_;
  struct ServiceEntry {
    HealthSample last;
    std::int64_t arrival_ns = 0;
  };
  std::map<std::string, ServiceEntry> services_;
  std::map<std::string, std::uint64_t> rejected_;
  std::uint64_t rejected_total_ = 0;
};

}  // namespace flydar::ground
