#include "flydar/ground/foxglove/messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "flydar/ground/base64.hpp"

namespace flydar::ground::foxglove {
using nlohmann::json;

namespace {
constexpr double kPi = std::numbers::pi;

// Checks `value` against the subset of JSON Schema the channels use (type, properties, items,
// minimum, maximum). Stricter than JSON Schema in one way: a property the schema does not declare
// is an error, and so is a declared one that is missing, so a misspelt field cannot slip through.
void validate(const json& schema, const json& value, const std::string& path, std::vector<std::string>& errors) {
  const std::string type = schema.value("type", "");
  auto fail = [&](const std::string& what) { errors.push_back(path + ": " + what); };
  if (type == "object") {
    if (!value.is_object()) return fail("expected an object");
    const auto& props = schema.at("properties");
    for (const auto& [key, v] : value.items()) {
      if (!props.contains(key)) fail("undeclared property '" + key + "'");
    }
    for (const auto& [key, sub] : props.items()) {
      if (!value.contains(key)) {
        fail("missing property '" + key + "'");
      } else {
        validate(sub, value.at(key), path + "." + key, errors);
      }
    }
  } else if (type == "array") {
    if (!value.is_array()) return fail("expected an array");
    for (std::size_t i = 0; i < value.size(); ++i) validate(schema.at("items"), value[i], path + "[" + std::to_string(i) + "]", errors);
  } else if (type == "number") {
    if (!value.is_number()) return fail("expected a number");
  } else if (type == "integer") {
    if (!value.is_number_integer()) return fail("expected an integer");
  } else if (type == "string") {
    if (!value.is_string()) return fail("expected a string");
  } else if (type == "boolean") {
    if (!value.is_boolean()) return fail("expected a boolean");
  } else {
    return fail("schema without a known type");
  }
  if (value.is_number() && schema.contains("minimum") && value.get<double>() < schema["minimum"].get<double>()) fail("below minimum");
  if (value.is_number() && schema.contains("maximum") && value.get<double>() > schema["maximum"].get<double>()) fail("above maximum");
}

void expect_valid(const std::string& schema_text, const std::string& message) {
  const json schema = json::parse(schema_text);
  const json value = json::parse(message);
  std::vector<std::string> errors;
  validate(schema, value, "$", errors);
  for (const auto& e : errors) ADD_FAILURE() << schema["title"] << " " << e;
}

std::set<std::string> property_names(const std::string& schema_text) {
  std::set<std::string> names;
  const json schema = json::parse(schema_text);
  for (const auto& [k, v] : schema.at("properties").items()) names.insert(k);
  return names;
}

// Periodic in the angle and without symmetries, so a wrong bin shows.
double expected_range(double a) { return 2.0 + std::sin(a) + 0.5 * std::cos(a); }

ScanSample ring_scan(std::size_t n) {
  // One revolution as the assembler cuts it: from north (pi/2) clockwise.
  ScanSample s;
  s.start_ns = 1'700'000'000'000'000'000;
  s.end_ns = s.start_ns + 170'000'000;
  s.seq = 4;
  s.range_min_m = 0.1f;
  s.range_max_m = 40.0f;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = kPi / 2 - 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
    s.angles_rad.push_back(static_cast<float>(a));
    s.ranges_m.push_back(static_cast<float>(expected_range(a)));
    s.quality.push_back(200);
  }
  return s;
}
}  // namespace

TEST(FoxgloveMessages, SchemasHaveTheWellKnownFields) {
  EXPECT_EQ(property_names(laser_scan_schema()),
            (std::set<std::string>{"timestamp", "frame_id", "pose", "start_angle", "end_angle", "ranges", "intensities"}));
  EXPECT_EQ(property_names(grid_schema()), (std::set<std::string>{"timestamp", "frame_id", "pose", "column_count", "cell_size",
                                                                  "row_stride", "cell_stride", "fields", "data"}));
  EXPECT_EQ(property_names(pose_in_frame_schema()), (std::set<std::string>{"timestamp", "frame_id", "pose"}));
  EXPECT_EQ(property_names(poses_in_frame_schema()), (std::set<std::string>{"timestamp", "frame_id", "poses"}));
  for (const auto& [feed, def] : channel_definitions()) {
    const json s = json::parse(def.schema);
    EXPECT_EQ(s["title"], def.schema_name) << def.topic;
    EXPECT_EQ(s["type"], "object") << def.topic;
    EXPECT_EQ(def.topic.front(), '/');
  }
}

TEST(FoxgloveMessages, EveryEncodingValidatesAgainstItsSchema) {
  RateSample r;
  r.stamp_ns = 1'700'000'000'123'456'789;
  r.rate_hz = 7.5;
  r.rate_rad_s = 7.5 * 2 * kPi;
  r.heading_rad = 1.0;
  r.heading_valid = true;
  r.state = EstimatorState::Tracking;
  expect_valid(rate_schema(), encode_rate(r));
  expect_valid(truth_rate_schema(), encode_truth_rate({r.stamp_ns, 7.49, 0.99}));

  PoseSample p;
  p.stamp_ns = r.stamp_ns;
  p.x_m = 1.5;
  p.y_m = -2.0;
  p.yaw_rad = 0.3;
  expect_valid(pose_in_frame_schema(), encode_pose(p));
  expect_valid(poses_in_frame_schema(), encode_trajectory({p, p}, p.stamp_ns));
  expect_valid(laser_scan_schema(), encode_laser_scan(ring_scan(100), &p));
  expect_valid(laser_scan_schema(), encode_laser_scan(ScanSample{}, nullptr));

  MapSample m;
  m.stamp_ns = r.stamp_ns;
  m.map = OccupancyMap::filled(4, 3, 0.05, OccupancyMap::kUnknown, {-1.0, 2.0, 0.0});
  expect_valid(grid_schema(), encode_grid(m));

  HealthSample h;
  h.service = "rate-estimator";
  h.host = "onboard";
  h.level = HealthLevel::Warn;
  h.rejected_by_reason = {{"nan", 3}};
  h.dropped_by_reason = {{"queue", 1}};
  expect_valid(health_schema(), encode_health(h));
}

TEST(FoxgloveMessages, GridCarriesTheCellsRowMajorFromTheOrigin) {
  MapSample m;
  m.stamp_ns = 5'000'000'001;
  m.map = OccupancyMap::filled(3, 2, 0.1, OccupancyMap::kFree, {-1.0, 2.0, kPi / 2});
  m.map.set(2, 1, OccupancyMap::kOccupied);
  m.map.set(0, 1, OccupancyMap::kUnknown);
  const json g = json::parse(encode_grid(m));
  EXPECT_EQ(g["frame_id"], "map");
  EXPECT_EQ(g["timestamp"]["sec"], 5);
  EXPECT_EQ(g["timestamp"]["nsec"], 1);
  EXPECT_EQ(g["column_count"], 3);
  EXPECT_EQ(g["row_stride"], 3);
  EXPECT_EQ(g["cell_stride"], 1);
  EXPECT_DOUBLE_EQ(g["cell_size"]["x"].get<double>(), 0.1);
  EXPECT_EQ(g["fields"][0]["type"], 2);  // INT8
  EXPECT_DOUBLE_EQ(g["pose"]["position"]["x"].get<double>(), -1.0);
  EXPECT_NEAR(g["pose"]["orientation"]["z"].get<double>(), std::sin(kPi / 4), 1e-12);
  EXPECT_NEAR(g["pose"]["orientation"]["w"].get<double>(), std::cos(kPi / 4), 1e-12);
  const auto data = base64_decode(g["data"].get<std::string>());
  ASSERT_TRUE(data.has_value());
  EXPECT_EQ(*data, (std::vector<std::uint8_t>{0, 0, 0, 0xFF, 0, 100}));
}

TEST(FoxgloveMessages, ScanIsResampledOntoEqualBins) {
  const std::size_t n = 360;
  ScanSample s = ring_scan(n);
  s.quality[10] = 0;              // no return
  s.ranges_m[20] = 50.0f;         // beyond range_max
  s.ranges_m[30] = std::nanf(""); // garbage
  const UniformScan u = resample_scan(s);
  ASSERT_EQ(u.ranges.size(), n);
  EXPECT_DOUBLE_EQ(u.start_angle, 0.0);
  EXPECT_NEAR(u.end_angle, 2 * kPi * (n - 1) / n, 1e-12);
  const double width = 2 * kPi / n;
  std::size_t empty = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (u.ranges[k] == 0.0f) {
      ++empty;
      continue;
    }
    EXPECT_NEAR(u.ranges[k], expected_range(width * static_cast<double>(k)), 1e-4) << k;
    EXPECT_EQ(u.intensities[k], 200.0f);
  }
  EXPECT_EQ(empty, 3u);  // exactly the three bad points
  const json j = json::parse(encode_laser_scan(s, nullptr));
  EXPECT_EQ(j["ranges"].size(), n);
  EXPECT_EQ(j["timestamp"]["sec"], s.end_ns / 1'000'000'000);
  EXPECT_DOUBLE_EQ(j["pose"]["orientation"]["w"].get<double>(), 1.0);
}

TEST(FoxgloveMessages, ScanIsPlacedAtTheSlamPose) {
  PoseSample p;
  p.x_m = 3.0;
  p.y_m = 4.0;
  p.yaw_rad = kPi;
  const json j = json::parse(encode_laser_scan(ring_scan(8), &p));
  EXPECT_DOUBLE_EQ(j["pose"]["position"]["x"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["pose"]["position"]["y"].get<double>(), 4.0);
  EXPECT_NEAR(j["pose"]["orientation"]["z"].get<double>(), 1.0, 1e-12);
}

TEST(FoxgloveMessages, NonFiniteAndNegativeValuesStayValidJson) {
  RateSample r;
  r.stamp_ns = -5;
  r.rate_hz = std::nan("");
  r.rate_variance = -1.0;
  const json j = json::parse(encode_rate(r));
  EXPECT_EQ(j["timestamp"]["sec"], 0);
  EXPECT_EQ(j["rate_hz"], 0.0);
  EXPECT_EQ(j["rate_std_hz"], 0.0);
  HealthSample h;
  h.service = "bad\xFFutf8";
  EXPECT_NO_THROW({
    const json parsed = json::parse(encode_health(h));
    EXPECT_TRUE(parsed.is_object());
  });
}

TEST(FoxgloveMessages, TrajectoryIsThinnedKeepingTheNewest) {
  std::vector<PoseSample> poses(12001);
  for (std::size_t i = 0; i < poses.size(); ++i) poses[i].x_m = static_cast<double>(i);
  const auto thin = thin_poses(poses, 5000);
  ASSERT_LE(thin.size(), 5000u);
  EXPECT_GE(thin.size(), 4000u);
  EXPECT_EQ(thin.back().x_m, 12000.0);
  for (std::size_t i = 1; i < thin.size(); ++i) EXPECT_EQ(thin[i].x_m - thin[i - 1].x_m, 3.0);  // evenly spaced
  EXPECT_EQ(thin_poses(poses, 0).size(), poses.size());
  const json j = json::parse(encode_trajectory(poses, 7, 100));
  ASSERT_LE(j["poses"].size(), 100u);
  EXPECT_EQ(j["poses"].back()["position"]["x"], 12000.0);
  expect_valid(poses_in_frame_schema(), j.dump());
}

TEST(FoxgloveMessages, DecimatorKeepsOneSamplePerPeriod) {
  Decimator d(50.0);
  int kept = 0;
  for (int i = 0; i < 1000; ++i) kept += d.keep(std::int64_t{i} * 1'000'000) ? 1 : 0;  // 1 kHz for 1 s
  EXPECT_EQ(kept, 50);
  EXPECT_TRUE(d.keep(0));           // time went backwards (a replay restarted): keep and restart
  EXPECT_FALSE(d.keep(1'000'000));
  EXPECT_TRUE(d.keep(20'000'000));
}

}  // namespace flydar::ground::foxglove
