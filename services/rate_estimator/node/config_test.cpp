// Every configuration file shipped for the rate estimator loads, and its values arrive.
#include <gtest/gtest.h>

#include <filesystem>

#include "flydar/rate_estimator/config.hpp"

using namespace flydar;
using namespace flydar::rate;

TEST(RateEstimatorConfig, ShippedFilesLoad) {
  const std::filesystem::path dir = std::filesystem::path(FLYDAR_SOURCE_DIR) / "services/rate_estimator/config";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ConfigMap map = ConfigMap::load_file(e.path().string());
    RateEstimatorConfig c;
    EXPECT_NO_THROW({
      load(map, c);
      map.finish();
    }) << e.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(RateEstimatorConfig, ValuesAndErrorsNameTheKey) {
  ConfigMap map = ConfigMap::from_string("method: paper\ntick_hz: 500\nown:\n  target_walk: 0.7\n  gyro_sample_hz: 1000\n  estimate_timing: true\n  iron:\n    memory_samples: 300\n", "r.yaml");
  RateEstimatorConfig c;
  load(map, c);
  map.finish();
  EXPECT_EQ(c.method, Method::Paper);
  EXPECT_EQ(c.tick_hz, 500.0);
  EXPECT_EQ(c.own.target_walk, 0.7);
  EXPECT_EQ(c.own.gyro_sample_hz, 1000.0);
  EXPECT_TRUE(c.own.estimate_timing);
  EXPECT_EQ(c.own.iron.memory_samples, 300.0);
  auto paper = make_estimator(c);
  EXPECT_EQ(paper->method(), Method::Paper);

  ConfigMap bad = ConfigMap::from_string("own:\n  target_walkk: 1\n", "bad.yaml");
  RateEstimatorConfig d;
  load(bad, d);
  try {
    bad.finish();
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "own.target_walkk");
    EXPECT_EQ(e.file(), "bad.yaml");
  }
  ConfigMap range = ConfigMap::from_string("tick_hz: 1\n", "range.yaml");
  EXPECT_THROW(load(range, d), ConfigError);
}
