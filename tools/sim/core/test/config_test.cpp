// Configuration: every shipped scenario YAML loads and runs; errors name file and key; the
// printed configuration loads back to the same values.
#include <gtest/gtest.h>

#include <filesystem>

#include "flydar/common/config.hpp"
#include "flydar/sim/simulation.hpp"
#include "test_util.hpp"

namespace flydar::sim {
namespace {

using testing::Scratch;

const std::string kScenarios = std::string(FLYDAR_SOURCE_DIR) + "/tools/sim/scenarios";

TEST(Config, EveryShippedScenarioLoadsAndStarts) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    SimConfig c = load_sim_config_file(entry.path().string());
    Simulation sim(c, World::load(c.world));
    EXPECT_GT(sim.duration_s(), 10.0);
    ++n;
  }
  EXPECT_GE(n, 5);
}

TEST(Config, ScenarioPresetsAndOverrides) {
  Scratch s;
  const auto path = s.put("c.yaml", "scenario: rig\nrig:\n  steps: 3\nmag:\n  sample_rate_hz: 50\n");
  SimConfig c = load_sim_config_file(path);
  EXPECT_EQ(c.scenario, Scenario::Rig);
  EXPECT_EQ(c.rig.steps, 3);
  EXPECT_EQ(c.mag.sample_rate_hz, 50.0);
  EXPECT_EQ(c.flight.rate_time_constant_s, c.rig.time_constant_s);  // rig preset
  EXPECT_EQ(c.flight.rate_noise_rms_hz, 0.0);
  c = load_sim_config_file(path, "hover");
  EXPECT_EQ(c.scenario, Scenario::Hover);
  EXPECT_EQ(c.flight.rate_noise_rms_hz, SimConfig{}.flight.rate_noise_rms_hz);
  EXPECT_THROW(make_scenario("loop"), std::invalid_argument);
}

TEST(Config, RelativePathsFollowTheYamlFile) {
  Scratch s;
  const auto path = s.put("c.yaml", "world: maps/x.yaml\nflight:\n  rate_csv: r.csv\n");
  const SimConfig c = load_sim_config_file(path);
  EXPECT_EQ(c.world, s.path("maps/x.yaml"));
  EXPECT_EQ(c.flight.rate_csv, s.path("r.csv"));
  EXPECT_EQ(load_sim_config_file(s.put("d.yaml", "world: office\n")).world, "office");
}

TEST(Config, ErrorsNameTheKey) {
  Scratch s;
  auto key_of = [&](const std::string& text) -> std::string {
    try {
      load_sim_config_file(s.put("e.yaml", text));
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("e.yaml"), std::string::npos);
      return e.key();
    }
    return "(no error)";
  };
  EXPECT_EQ(key_of("gyro:\n  range_dps: fast\n"), "gyro.range_dps");
  EXPECT_EQ(key_of("gyro:\n  over_range: melt\n"), "gyro.over_range");
  EXPECT_EQ(key_of("mag:\n  soft_iron: [1, 0, 0]\n"), "mag.soft_iron");
  EXPECT_EQ(key_of("imu:\n  offset_m: [1, 2]\n"), "imu.offset_m");
  EXPECT_EQ(key_of("laser:\n  rate_hz: -5\n"), "laser.rate_hz");
  EXPECT_EQ(key_of("scenario: orbit\n"), "scenario");
  EXPECT_EQ(key_of("flight:\n  hover_hz: 5\n"), "flight.hover_hz");
  EXPECT_EQ(key_of("lazer:\n  enabled: false\n"), "lazer");
}

TEST(Config, PrintedConfigurationLoadsBackIdentically) {
  Scratch s;
  SimConfig c = make_scenario("hover");
  c.seed = 77;
  c.mag.soft_iron[1] = 0.123456789;
  c.laser.angle_field = LaserAngleField::Heading;
  c.imu.offset_m = Eigen::Vector3d(0.1, -0.2, 0.3);
  c.flight.start_x_m = 2.5;
  const std::string text = dump_sim_config(c);
  EXPECT_NE(text.find("# paper III-C"), std::string::npos);  // sources are printed
  const SimConfig back = load_sim_config_file(s.put("p.yaml", text));
  EXPECT_EQ(dump_sim_config(back), text);
  EXPECT_EQ(back.mag.soft_iron[1], 0.123456789);
  EXPECT_EQ(back.seed, 77u);
  EXPECT_TRUE(std::isnan(back.flight.start_y_m));
}

TEST(Config, ValidateRejectsInconsistentSettings) {
  SimConfig c;
  c.imu.rate_hz = 2000;
  EXPECT_THROW(validate(c), std::invalid_argument);  // faster than the raw gyro
  c = SimConfig{};
  c.mag.jitter_us = 6000;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = SimConfig{};
  c.laser.range_min_m = 30;
  EXPECT_THROW(validate(c), std::invalid_argument);
  EXPECT_NO_THROW(validate(SimConfig{}));
}

}  // namespace
}  // namespace flydar::sim
