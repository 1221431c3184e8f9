#include "flydar/play/config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "flydar/common/config.hpp"

namespace flydar::play {
namespace {

TEST(PlayConfig, TheShippedYamlLoadsWithTheDefaults) {
  PlayConfig c;
  c.rate = 7.0;
  load_play_config(std::string(FLYDAR_SOURCE_DIR) + "/tools/play/play.yaml", c);
  const PlayConfig d;
  EXPECT_EQ(c.rate, d.rate);
  EXPECT_EQ(c.end_s, d.end_s);
  EXPECT_EQ(c.wait_readers, d.wait_readers);
  EXPECT_TRUE(c.topics.empty());
  EXPECT_FALSE(c.fast);
}

TEST(PlayConfig, ValuesAreReadAndBadKeysNamed) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("flydar_play_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "p.yaml").string();
  std::ofstream(path) << "rate: 2.5\ntopics: [flydar/imu, flydar/rate]\nfast: true\n";
  PlayConfig c;
  load_play_config(path, c);
  EXPECT_EQ(c.rate, 2.5);
  EXPECT_EQ(c.topics, (std::vector<std::string>{"flydar/imu", "flydar/rate"}));
  EXPECT_TRUE(c.fast);
  std::ofstream(path) << "rate: 0\n";
  EXPECT_THROW(load_play_config(path, c), ConfigError);
  std::ofstream(path) << "speed: 2\n";
  try {
    load_play_config(path, c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "speed");
  }
}

}  // namespace
}  // namespace flydar::play
