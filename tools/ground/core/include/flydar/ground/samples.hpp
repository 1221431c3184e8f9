#pragma once
// The samples the ground station's core is fed: plain copies of the contract types (idl/) that
// carry what the view, the snapshots and the Foxglove channels need. The node converts DDS
// samples into these (node/convert.hpp); tests build them directly. Times are host-clock ns.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "flydar/map/occupancy_map.hpp"

namespace flydar::ground {

enum class EstimatorState { Initialising, Tracking, Lost };
enum class EstimatorMethod { Paper, Own };

struct RateSample {                 // flydar/rate (RateEstimate)
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;
  EstimatorMethod method = EstimatorMethod::Own;
  EstimatorState state = EstimatorState::Initialising;
  double rate_rad_s = 0.0;          // FRD z sense
  double rate_hz = 0.0;
  double heading_rad = 0.0;         // compass heading from magnetic north, [0, 2 pi)
  bool heading_valid = false;
  double gyro_bias_rad_s = 0.0;
  double rate_variance = 0.0;       // (rad/s)^2
  bool gyro_saturated = false;
  std::uint32_t revolution = 0;
};

struct ScanSample {                 // flydar/scan (PlanarScan), ENU scan frame
  std::int64_t start_ns = 0;
  std::int64_t end_ns = 0;
  std::uint32_t revolution = 0;
  std::uint32_t seq = 0;
  std::vector<float> angles_rad;    // CCW from east
  std::vector<float> ranges_m;      // 0 = no return
  std::vector<std::uint8_t> quality;  // empty or one per point; 0 = no return
  double mean_rate_rad_s = 0.0;
  float range_min_m = 0.0f;
  float range_max_m = 0.0f;
};

struct PoseSample {                 // flydar/pose (Pose2DStamped), frame "map" (ENU)
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;
  std::uint32_t scan_revolution = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;             // CCW from map x
  std::array<double, 9> covariance{};
  bool loop_closed = false;
};

struct MapSample {                  // flydar/map (OccupancyGrid)
  std::int64_t stamp_ns = 0;
  std::uint32_t seq = 0;
  OccupancyMap map;
};

enum class HealthLevel { Ok, Warn, Error };

struct HealthSample {               // flydar/health (Health), one per service and second
  std::string service;
  std::int64_t stamp_ns = 0;
  std::string host;
  std::uint32_t pid = 0;
  HealthLevel level = HealthLevel::Ok;
  std::string message;
  double uptime_s = 0.0;
  std::uint64_t samples_in = 0;
  std::uint64_t samples_out = 0;
  std::uint64_t rejected = 0;
  std::uint64_t dropped = 0;
  std::vector<std::pair<std::string, std::uint64_t>> rejected_by_reason;
  std::vector<std::pair<std::string, std::uint64_t>> dropped_by_reason;
  double latency_p50_ms = 0.0;
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
  double cpu_percent = 0.0;
  double rss_mb = 0.0;
};

struct TruthRateSample {            // flydar/truth/rate (simulator only)
  std::int64_t stamp_ns = 0;
  double rate_hz = 0.0;
  double heading_rad = 0.0;
};

struct TruthPoseSample {            // flydar/truth/pose (simulator only), ENU world frame
  std::int64_t stamp_ns = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double yaw_rad = 0.0;
};

const char* to_string(EstimatorState s);
const char* to_string(EstimatorMethod m);
const char* to_string(HealthLevel l);

}  // namespace flydar::ground
