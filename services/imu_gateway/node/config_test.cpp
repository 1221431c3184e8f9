// Every configuration file shipped for the IMU gateway loads, and its values arrive.
#include <gtest/gtest.h>

#include <filesystem>

#include "flydar/imu_gateway/config.hpp"

using namespace flydar;
using namespace flydar::imu;

TEST(ImuGatewayConfig, ShippedFilesLoad) {
  const std::filesystem::path dir = std::filesystem::path(FLYDAR_SOURCE_DIR) / "services/imu_gateway/config";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ConfigMap map = ConfigMap::load_file(e.path().string());
    std::string device, replay, publish;
    std::uint32_t baud = 0;
    double read_period_ms = 0.0;
    SampleBuilderConfig c;
    EXPECT_NO_THROW({
      map.get("device", device).get("baud", baud).get("replay", replay).get("read_period_ms", read_period_ms, 0.0, 50.0);
      map.get_enum("publish", publish, {{"samples", "samples"}, {"batches", "batches"}, {"both", "both"}});
      ConfigMap g = map.section("gateway");
      load(g, c);
      map.finish();
    }) << e.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(ImuGatewayConfig, ValuesArriveAndBadOnesNameTheirKey) {
  ConfigMap map = ConfigMap::from_string("gyro_range_dps: 1000\nsource: scaled\nclock:\n  bucket_s: 0.25\n", "g.yaml");
  SampleBuilderConfig c;
  load(map, c);
  map.finish();
  EXPECT_NEAR(c.gyro_range_rad_s, 17.453293, 1e-6);
  EXPECT_EQ(c.source, SourceChoice::ScaledImu);
  EXPECT_EQ(c.clock.bucket_s, 0.25);
  ConfigMap bad = ConfigMap::from_string("source: lowres\n", "bad.yaml");
  try {
    load(bad, c);
    FAIL() << "bad source accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "source");
  }
}
