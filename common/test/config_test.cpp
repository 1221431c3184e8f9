#include "flydar/common/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using flydar::ConfigError;
using flydar::ConfigMap;

namespace {
enum class Mode { Paper, Own };
struct Settings {
  double tick_hz = 200.0;
  int window = 10;
  bool verbose = false;
  std::string name = "x";
  Mode mode = Mode::Own;
  std::vector<double> offsets;
  double nested_gain = 1.0;
};
void load(ConfigMap map, Settings& s) {
  map.get("tick_hz", s.tick_hz, 1.0, 10000.0).get("window", s.window).get("verbose", s.verbose).get("name", s.name);
  map.get_enum("method", s.mode, {{"paper", Mode::Paper}, {"own", Mode::Own}});
  map.get("offsets", s.offsets);
  map.section("filter").get("gain", s.nested_gain);
  map.finish();
}
template <typename F>
ConfigError expect_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected ConfigError";
  return ConfigError("", "", 0, "");
}
}  // namespace

TEST(Config, ReadsValuesAndKeepsDefaults) {
  Settings s;
  load(ConfigMap::from_string("tick_hz: 500\nmethod: paper\noffsets: [1, 2.5]\nfilter:\n  gain: 3\n", "a.yaml"), s);
  EXPECT_EQ(s.tick_hz, 500.0);
  EXPECT_EQ(s.window, 10);
  EXPECT_EQ(s.mode, Mode::Paper);
  ASSERT_EQ(s.offsets.size(), 2u);
  EXPECT_EQ(s.offsets[1], 2.5);
  EXPECT_EQ(s.nested_gain, 3.0);
}

TEST(Config, EmptyFileIsAllDefaults) {
  Settings s;
  load(ConfigMap::from_string("", "empty.yaml"), s);
  EXPECT_EQ(s.tick_hz, 200.0);
}

TEST(Config, UnknownKeyNamesFileKeyAndLine) {
  Settings s;
  auto e = expect_error([&] { load(ConfigMap::from_string("tick_hz: 100\ntick_hzz: 3\n", "svc.yaml"), s); });
  EXPECT_EQ(e.file(), "svc.yaml");
  EXPECT_EQ(e.key(), "tick_hzz");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("svc.yaml:2"), std::string::npos) << e.what();
}

TEST(Config, UnknownNestedKey) {
  Settings s;
  auto e = expect_error([&] { load(ConfigMap::from_string("filter:\n  gain: 2\n  gian: 3\n", "n.yaml"), s); });
  EXPECT_EQ(e.key(), "filter.gian");
  EXPECT_EQ(e.line(), 3);
}

TEST(Config, WrongTypeNamesKey) {
  Settings s;
  auto e = expect_error([&] { load(ConfigMap::from_string("window: ten\n", "t.yaml"), s); });
  EXPECT_EQ(e.key(), "window");
  EXPECT_EQ(e.line(), 1);
  e = expect_error([&] { load(ConfigMap::from_string("verbose: maybe\n", "t.yaml"), s); });
  EXPECT_EQ(e.key(), "verbose");
  e = expect_error([&] { load(ConfigMap::from_string("filter: 3\n", "t.yaml"), s); });
  EXPECT_EQ(e.key(), "filter");
}

TEST(Config, RangeAndEnumChecked) {
  Settings s;
  auto e = expect_error([&] { load(ConfigMap::from_string("tick_hz: 0\n", "r.yaml"), s); });
  EXPECT_EQ(e.key(), "tick_hz");
  EXPECT_NE(std::string(e.what()).find("must lie in"), std::string::npos);
  e = expect_error([&] { load(ConfigMap::from_string("method: magic\n", "r.yaml"), s); });
  EXPECT_NE(std::string(e.what()).find("paper, own"), std::string::npos) << e.what();
}

TEST(Config, MissingFileAndSyntaxError) {
  auto e = expect_error([] { ConfigMap::load_file("/nonexistent/flydar.yaml"); });
  EXPECT_EQ(e.file(), "/nonexistent/flydar.yaml");
  e = expect_error([] { ConfigMap::from_string("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_GT(e.line(), 0);
  e = expect_error([] { ConfigMap::from_string("- 1\n- 2\n", "list.yaml"); });
  EXPECT_NE(std::string(e.what()).find("mapping"), std::string::npos);
}

TEST(Config, LoadsFromDisk) {
  const auto path = std::filesystem::temp_directory_path() / "flydar_config_test.yaml";
  std::ofstream(path) << "window: 42\n";
  Settings s;
  load(ConfigMap::load_file(path.string()), s);
  EXPECT_EQ(s.window, 42);
  std::filesystem::remove(path);
}

TEST(Config, AcceptedSectionIsNotChecked) {
  auto map = ConfigMap::from_string("other:\n  anything: 1\n", "a.yaml");
  map.accept("other");
  EXPECT_NO_THROW(map.finish());
}
