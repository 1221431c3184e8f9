#pragma once
// Every topic name of the system, in one place, with its QoS family. The types are in idl/.
//
// | topic               | type           | family  |
// |---------------------|----------------|---------|
// | flydar/imu          | ImuSample      | Stream  |
// | flydar/imu_batch    | ImuBatch       | Stream  |
// | flydar/rate         | RateEstimate   | Stream  |
// | flydar/laser        | RangeBatch     | Stream  |
// | flydar/scan         | PlanarScan     | Stream  |
// | flydar/pose         | Pose2DStamped  | Stream  |
// | flydar/map          | OccupancyGrid  | Latest  |
// | flydar/health       | Health         | Health  |
// | flydar/truth/rate   | TruthRate      | Stream  |
// | flydar/truth/pose   | TruthPose      | Stream  |
// | flydar/truth/laser  | TruthLaser     | Stream  |
#include <string_view>

namespace flydar::topics {

inline constexpr std::string_view kImu = "flydar/imu";
inline constexpr std::string_view kImuBatch = "flydar/imu_batch";  // the gateway's reads, batched (opt-in)
inline constexpr std::string_view kRate = "flydar/rate";
inline constexpr std::string_view kLaser = "flydar/laser";
inline constexpr std::string_view kScan = "flydar/scan";
inline constexpr std::string_view kPose = "flydar/pose";
inline constexpr std::string_view kMap = "flydar/map";
inline constexpr std::string_view kHealth = "flydar/health";
inline constexpr std::string_view kTruthRate = "flydar/truth/rate";
inline constexpr std::string_view kTruthPose = "flydar/truth/pose";
inline constexpr std::string_view kTruthLaser = "flydar/truth/laser";

// QoS families (defaults in qos.cpp; a data_writer / data_reader profile named after the topic in
// the loaded XML file replaces them):
//  Stream: RELIABLE, VOLATILE, KEEP_LAST (depth per topic), bounded resource limits.
//  Latest: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 - late joiners get the newest sample.
//  Health: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per instance (keyed by service), 64 instances.
enum class QosFamily { Stream, Latest, Health };

QosFamily family_of(std::string_view topic);
// History depth of a Stream topic (about one second of data at its nominal rate, bounded).
int stream_depth(std::string_view topic);

}  // namespace flydar::topics
