#pragma once
// What flydar-ground shows in Foxglove: the channels, their JSON Schemas and the JSON encoding of
// each core sample. Well-known Foxglove types (foxglove/schemas: foxglove.LaserScan, foxglove.Grid,
// foxglove.PoseInFrame, foxglove.PosesInFrame) so the 3D panel draws them; plain flydar.* objects
// for the plot and the table panels. Every message validates against its channel's schema (tested).
//
// Frames: everything is in frame "map" (ENU: x magnetic east, y magnetic north). A scan is placed
// at the latest SLAM pose (or the origin before the first one). Scan points have per-point angles
// in the contract; foxglove.LaserScan assumes equally spaced bearings, so each scan is resampled
// onto as many equal bins over [0, 2 pi) as it has points, each bin taking its nearest return
// (range 0 where a bin has none).
#include <string>
#include <vector>

#include "flydar/ground/foxglove/protocol.hpp"
#include "flydar/ground/samples.hpp"

namespace flydar::ground::foxglove {

inline constexpr const char* kFrameId = "map";

struct ChannelDef {
  std::string topic;
  std::string schema_name;
  std::string schema;       // JSON Schema text
  bool latched = false;
};

// The channels in the order they are advertised.
enum class Feed { Rate, TruthRate, Scan, Pose, Trajectory, Map, Health };
std::vector<std::pair<Feed, ChannelDef>> channel_definitions();

// Schemas (JSON Schema text).
std::string laser_scan_schema();
std::string grid_schema();
std::string pose_in_frame_schema();
std::string poses_in_frame_schema();
std::string rate_schema();
std::string truth_rate_schema();
std::string health_schema();

// Encodings (compact JSON text).
std::string encode_rate(const RateSample& s);
std::string encode_truth_rate(const TruthRateSample& s);
std::string encode_laser_scan(const ScanSample& s, const PoseSample* pose);
std::string encode_grid(const MapSample& s);
std::string encode_pose(const PoseSample& s);
// At most `max_poses` poses (0: all), evenly thinned, always with the newest.
std::vector<PoseSample> thin_poses(const std::vector<PoseSample>& poses, std::size_t max_poses);
// The trajectory as foxglove.PosesInFrame, thinned to `max_poses`.
std::string encode_trajectory(const std::vector<PoseSample>& poses, std::int64_t stamp_ns, std::size_t max_poses = 5000);
std::string encode_health(const HealthSample& s);

// The scan resampled as described above (exposed for tests).
struct UniformScan {
  double start_angle = 0.0;
  double end_angle = 0.0;
  std::vector<float> ranges;
  std::vector<float> intensities;
};
UniformScan resample_scan(const ScanSample& s);

// Keeps one sample per period of sample time (stamps going backwards restart it).
class Decimator {
 public:
  explicit Decimator(double rate_hz) : period_ns_(rate_hz > 0 ? static_cast<std::int64_t>(1e9 / rate_hz) : 0) {}
  bool keep(std::int64_t stamp_ns);

 private:
  std::int64_t period_ns_;
  bool started_ = false;
  std::int64_t last_ns_ = 0;
};

}  // namespace flydar::ground::foxglove
