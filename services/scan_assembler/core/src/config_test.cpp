#include "flydar/scan_assembler/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace flydar::scan;
using flydar::ConfigError;
using flydar::ConfigMap;

TEST(AssemblerConfig, ShippedFileLoads) {
  const std::string path = std::string(FLYDAR_SOURCE_DIR) + "/services/scan_assembler/node/scan_assembler.yaml";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  auto map = ConfigMap::load_file(path);
  AssemblerConfig c;
  load_assembler_config(map, c);
  EXPECT_EQ(c.angle_mode, AngleMode::PerSample);
  EXPECT_GT(c.range_max_m, c.range_min_m);
}

TEST(AssemblerConfig, ErrorsNameTheKey) {
  auto key_of = [](const std::string& yaml) {
    try {
      auto map = ConfigMap::from_string(yaml, "sa.yaml");
      AssemblerConfig c;
      load_assembler_config(map, c);
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(key_of("angle_mode: sideways\n"), "angle_mode");
  EXPECT_EQ(key_of("mount_x_m: far\n"), "mount_x_m");
  EXPECT_EQ(key_of("min_rate_hz: 0\n"), "min_rate_hz");
  EXPECT_EQ(key_of("range_min_m: 3\nrange_max_m: 1\n"), "range_max_m");
  EXPECT_EQ(key_of("angle_modes: paper\n"), "angle_modes");
  EXPECT_EQ(key_of("angle_mode: paper\n"), "(accepted)");
}
