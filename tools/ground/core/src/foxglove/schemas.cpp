// JSON Schemas of the Foxglove channels, written from the field lists of foxglove/schemas
// (LaserScan, Grid, PoseInFrame, PosesInFrame) and for flydar's own plot/table messages.
#include <nlohmann/json.hpp>

#include "flydar/ground/foxglove/messages.hpp"

namespace flydar::ground::foxglove {
using nlohmann::json;

namespace {
json number(const char* description) { return {{"type", "number"}, {"description", description}}; }
json integer(const char* description, std::int64_t minimum = 0) {
  return {{"type", "integer"}, {"minimum", minimum}, {"description", description}};
}
json string(const char* description) { return {{"type", "string"}, {"description", description}}; }
json boolean(const char* description) { return {{"type", "boolean"}, {"description", description}}; }

json time_schema(const char* description) {
  return {{"type", "object"},
          {"title", "time"},
          {"description", description},
          {"properties",
           {{"sec", {{"type", "integer"}, {"minimum", 0}}}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
}

json vector3_schema() {
  return {{"title", "foxglove.Vector3"},
          {"type", "object"},
          {"properties", {{"x", number("x coordinate length")}, {"y", number("y coordinate length")}, {"z", number("z coordinate length")}}}};
}

json quaternion_schema() {
  return {{"title", "foxglove.Quaternion"},
          {"type", "object"},
          {"properties", {{"x", number("x value")}, {"y", number("y value")}, {"z", number("z value")}, {"w", number("w value")}}}};
}

json pose_schema(const char* description) {
  return {{"title", "foxglove.Pose"},
          {"description", description},
          {"type", "object"},
          {"properties", {{"position", vector3_schema()}, {"orientation", quaternion_schema()}}}};
}

json object_schema(const char* title, const char* description, json properties) {
  return {{"title", title}, {"description", description}, {"type", "object"}, {"properties", std::move(properties)}};
}
}  // namespace

std::string laser_scan_schema() {
  return object_schema("foxglove.LaserScan", "A single scan from a planar laser range-finder",
                       {{"timestamp", time_schema("Timestamp of scan")},
                        {"frame_id", string("Frame of reference")},
                        {"pose", pose_schema("Origin of scan relative to frame of reference")},
                        {"start_angle", number("Bearing of first point, in radians")},
                        {"end_angle", number("Bearing of last point, in radians")},
                        {"ranges", {{"type", "array"}, {"items", {{"type", "number"}}}, {"description", "Distance of detections from origin"}}},
                        {"intensities", {{"type", "array"}, {"items", {{"type", "number"}}}, {"description", "Intensity of detections"}}}})
      .dump();
}

std::string grid_schema() {
  json numeric_type = {{"title", "foxglove.NumericType"}, {"type", "integer"}, {"minimum", 0}, {"maximum", 8},
                       {"description", "0 UNKNOWN, 1 UINT8, 2 INT8, 3 UINT16, 4 INT16, 5 UINT32, 6 INT32, 7 FLOAT32, 8 FLOAT64"}};
  json field = object_schema("foxglove.PackedElementField", "A field present within each element in a byte array of packed elements",
                             {{"name", string("Name of the field")},
                              {"offset", integer("Byte offset from start of data buffer")},
                              {"type", numeric_type}});
  return object_schema("foxglove.Grid", "A 2D grid of data",
                       {{"timestamp", time_schema("Timestamp of grid")},
                        {"frame_id", string("Frame of reference")},
                        {"pose", pose_schema("Origin of grid's corner relative to frame of reference")},
                        {"column_count", integer("Number of grid columns")},
                        {"cell_size",
                         {{"title", "foxglove.Vector2"},
                          {"type", "object"},
                          {"description", "Size of single grid cell along x and y axes, relative to `pose`"},
                          {"properties", {{"x", number("x coordinate length")}, {"y", number("y coordinate length")}}}}},
                        {"row_stride", integer("Number of bytes between rows in `data`")},
                        {"cell_stride", integer("Number of bytes between cells within a row in `data`")},
                        {"fields", {{"type", "array"}, {"items", field}, {"description", "Fields in `data`"}}},
                        {"data", {{"type", "string"}, {"contentEncoding", "base64"}, {"description", "Grid cell data, row-major (y-major)"}}}})
      .dump();
}

std::string pose_in_frame_schema() {
  return object_schema("foxglove.PoseInFrame", "A timestamped pose in a reference frame",
                       {{"timestamp", time_schema("Timestamp of pose")},
                        {"frame_id", string("Frame of reference for pose position and orientation")},
                        {"pose", pose_schema("Pose in 3D space")}})
      .dump();
}

std::string poses_in_frame_schema() {
  return object_schema("foxglove.PosesInFrame", "An array of timestamped poses in a reference frame",
                       {{"timestamp", time_schema("Timestamp of the poses")},
                        {"frame_id", string("Frame of reference for pose position and orientation")},
                        {"poses", {{"type", "array"}, {"items", pose_schema("Pose in 3D space")}, {"description", "Poses in 3D space"}}}})
      .dump();
}

std::string rate_schema() {
  return object_schema("flydar.Rate", "Spin rate and heading estimate (flydar/rate)",
                       {{"timestamp", time_schema("Estimator tick instant")},
                        {"seq", integer("Estimator tick number")},
                        {"rate_hz", number("Spin rate, Hz")},
                        {"rate_rad_s", number("Spin rate, rad/s (FRD z sense)")},
                        {"rate_std_hz", number("Standard deviation of the rate, Hz")},
                        {"heading_deg", number("Compass heading of body +x from magnetic north, deg, [0, 360)")},
                        {"heading_valid", boolean("False when the method gives no heading")},
                        {"gyro_bias_rad_s", number("True rate minus gyro z, rad/s")},
                        {"gyro_saturated", boolean("Gyro z clipped in the latest IMU sample")},
                        {"state", string("initialising, tracking or lost")},
                        {"method", string("paper or own")},
                        {"revolution", integer("Magnetic-north crossings since lock")}})
      .dump();
}

std::string truth_rate_schema() {
  return object_schema("flydar.TruthRate", "Simulator truth of the spin rate and heading (flydar/truth/rate)",
                       {{"timestamp", time_schema("Truth instant")},
                        {"rate_hz", number("True spin rate, Hz")},
                        {"heading_deg", number("True compass heading, deg")}})
      .dump();
}

std::string health_schema() {
  json counters = {{"type", "array"},
                   {"items", object_schema("flydar.Counter", "A named counter", {{"name", string("Reason")}, {"value", integer("Count")}})},
                   {"description", "Counts by reason"}};
  return object_schema("flydar.Health", "One service's health report (flydar/health)",
                       {{"timestamp", time_schema("Report instant")},
                        {"service", string("Service instance")},
                        {"host", string("Host name")},
                        {"pid", integer("Process id")},
                        {"level", string("ok, warn or error")},
                        {"message", string("Human-readable state")},
                        {"uptime_s", number("Seconds since start")},
                        {"samples_in", integer("Samples accepted")},
                        {"samples_out", integer("Samples published")},
                        {"rejected", integer("Samples rejected")},
                        {"dropped", integer("Samples dropped")},
                        {"rejected_by_reason", counters},
                        {"dropped_by_reason", counters},
                        {"latency_p50_ms", number("Median input-to-output latency, ms")},
                        {"latency_p99_ms", number("99th percentile latency, ms")},
                        {"latency_max_ms", number("Largest latency, ms")},
                        {"cpu_percent", number("CPU, % of one core")},
                        {"rss_mb", number("Resident set size, MiB")}})
      .dump();
}

std::vector<std::pair<Feed, ChannelDef>> channel_definitions() {
  return {
      {Feed::Rate, {"/flydar/rate", "flydar.Rate", rate_schema(), false}},
      {Feed::TruthRate, {"/flydar/truth/rate", "flydar.TruthRate", truth_rate_schema(), false}},
      {Feed::Scan, {"/flydar/scan", "foxglove.LaserScan", laser_scan_schema(), false}},
      {Feed::Pose, {"/flydar/pose", "foxglove.PoseInFrame", pose_in_frame_schema(), true}},
      {Feed::Trajectory, {"/flydar/trajectory", "foxglove.PosesInFrame", poses_in_frame_schema(), true}},
      {Feed::Map, {"/flydar/map", "foxglove.Grid", grid_schema(), true}},
      {Feed::Health, {"/flydar/health", "flydar.Health", health_schema(), false}},
  };
}

}  // namespace flydar::ground::foxglove
