#include "flydar/launch/service_set.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "flydar/common/config.hpp"

namespace flydar::launch {
namespace {

ServiceSet parse(const std::string& yaml, const Lookup& extra = {}) {
  return parse_service_set(yaml, "test.yaml", "/sets", extra);
}

std::vector<std::string> names(const ServiceSet& s) {
  std::vector<std::string> out;
  for (const auto& x : s.services) out.push_back(x.name);
  return out;
}

// The ConfigError message of parsing `yaml` (empty if it parses).
std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ServiceSet, ParsesEveryFieldAndExpandsVariables) {
  const auto set = parse(R"(
name: demo
vars: {DEV: "serial:///dev/ttyACM0:921600", LEVEL: warn}
dds: {profile_template: ../dds/lan.xml}
stop_grace_s: 2.5
services:
  gw:
    executable: flydar-imu-gateway
    args: [--device, "${DEV}", --name, "${SERVICE}/${FLYDAR_SERVICE}"]
    env: {FLYDAR_LOG_LEVEL: "${LEVEL}", PLAIN: 1}
    identity: imu-gateway
    restart: always
    max_restarts: 3
    backoff_initial_s: 0.25
    backoff_factor: 3
    backoff_max_s: 8
    healthy_run_s: 12
    ready_s: 1.5
    log: "gw-${SET_NAME}.log"
    use_dds_profile: false
    stop_set_on_exit: true
    stop_grace_s: 1
)",
                         [](std::string_view n) -> std::optional<std::string> {
                           if (n == "LEVEL") return std::string("debug");  // caller's variables win over vars
                           return std::nullopt;
                         });
  EXPECT_EQ(set.name, "demo");
  EXPECT_EQ(set.dds_profile_template, "/dds/lan.xml");
  EXPECT_DOUBLE_EQ(set.stop_grace_s, 2.5);
  ASSERT_EQ(set.services.size(), 1u);
  const auto& s = set.services[0];
  EXPECT_EQ(s.executable, "flydar-imu-gateway");
  EXPECT_EQ(s.args, (std::vector<std::string>{"--device", "serial:///dev/ttyACM0:921600", "--name", "gw/imu-gateway"}));
  ASSERT_EQ(s.env.size(), 2u);
  EXPECT_EQ(s.env[0], (std::pair<std::string, std::string>{"FLYDAR_LOG_LEVEL", "debug"}));
  EXPECT_EQ(s.env[1], (std::pair<std::string, std::string>{"PLAIN", "1"}));
  EXPECT_EQ(s.identity, "imu-gateway");
  EXPECT_EQ(s.restart.mode, RestartMode::Always);
  EXPECT_EQ(s.restart.max_restarts, 3);
  EXPECT_DOUBLE_EQ(s.restart.backoff_initial_s, 0.25);
  EXPECT_DOUBLE_EQ(s.restart.backoff_factor, 3.0);
  EXPECT_DOUBLE_EQ(s.restart.backoff_max_s, 8.0);
  EXPECT_DOUBLE_EQ(s.restart.healthy_run_s, 12.0);
  EXPECT_DOUBLE_EQ(s.ready_s, 1.5);
  EXPECT_EQ(s.log_file, "gw-demo.log");
  EXPECT_FALSE(s.use_dds_profile);
  EXPECT_TRUE(s.stop_set_on_exit);
  EXPECT_DOUBLE_EQ(s.stop_grace_s, 1.0);
}

TEST(ServiceSet, DefaultsAreSensible) {
  const auto set = parse("name: x\nservices:\n  a: {executable: /bin/true}\n");
  ASSERT_EQ(set.services.size(), 1u);
  const auto& s = set.services[0];
  EXPECT_EQ(s.identity, "a");
  EXPECT_EQ(s.log_file, "a.log");
  EXPECT_EQ(s.restart.mode, RestartMode::OnFailure);
  EXPECT_TRUE(s.use_dds_profile);
  EXPECT_TRUE(set.dds_profile_template.empty());
}

TEST(ServiceSet, StartOrderFollowsDependenciesThenFileOrder) {
  const auto set = parse(R"(
name: order
services:
  slam: {executable: s, after: [assembler]}
  assembler: {executable: a, after: [estimator, laser]}
  imu: {executable: i}
  estimator: {executable: e, after: [imu]}
  laser: {executable: l}
  ground: {executable: g}
)");
  EXPECT_EQ(names(set), (std::vector<std::string>{"imu", "estimator", "laser", "assembler", "slam", "ground"}));
}

TEST(ServiceSet, DisabledServicesAreLeftOutAndDependenciesOnThemDropped) {
  ::setenv("FLYDAR_SET_TEST_SLAM", "true", 1);
  const std::string yaml = R"(
name: onboard
services:
  gw: {executable: g}
  slam: {executable: s, enabled: "${FLYDAR_SET_TEST_SLAM:-false}"}
  rec: {executable: r, after: [slam, gw]}
)";
  EXPECT_EQ(names(parse(yaml)), (std::vector<std::string>{"gw", "slam", "rec"}));
  ::unsetenv("FLYDAR_SET_TEST_SLAM");
  const auto set = parse(yaml);
  EXPECT_EQ(names(set), (std::vector<std::string>{"gw", "rec"}));
  EXPECT_EQ(set.disabled, (std::vector<std::string>{"slam"}));
  EXPECT_EQ(set.services[1].after, (std::vector<std::string>{"gw"}));
}

TEST(ServiceSet, VarsExpandInOrderAndTheEnvironmentWins) {
  ::setenv("FLYDAR_SET_TEST_PORT", "7400", 1);
  const auto set = parse(R"(
name: v
vars:
  BASE: "${SET_DIR}/cfg"
  FILE: "${BASE}/x.yaml"
  FLYDAR_SET_TEST_PORT: "11811"
services:
  a: {executable: x, args: ["${FILE}", "${FLYDAR_SET_TEST_PORT}"]}
)");
  ::unsetenv("FLYDAR_SET_TEST_PORT");
  EXPECT_EQ(set.services.at(0).args, (std::vector<std::string>{"/sets/cfg/x.yaml", "7400"}));
}

TEST(ServiceSet, ADisabledServiceMayNameUnsetVariables) {
  const auto set = parse(R"(
name: v
services:
  a: {executable: x}
  server: {executable: fastdds, args: ["${FLYDAR_SURELY_UNSET_ADDR}"], enabled: "${FLYDAR_SURELY_UNSET_FLAG:-false}"}
)");
  EXPECT_EQ(names(set), (std::vector<std::string>{"a"}));
}

TEST(ServiceSet, ErrorsNameFileKeyAndLine) {
  struct Case {
    std::string yaml;
    std::vector<std::string> expected;  // substrings of the message
  };
  const std::vector<Case> cases = {
      {"services:\n  a: {executable: x}\n", {"test.yaml", "'name'", "required"}},
      {"name: x\n", {"'services'", "required"}},
      {"name: x\nservices:\n  a: {args: [1]}\n", {"services.a.executable", "required"}},
      {"name: x\nservices:\n  a: {executable: x, restrat: always}\n", {"services.a.restrat", ":3"}},
      {"name: x\nservices:\n  a: {executable: x, restart: sometimes}\n", {"services.a.restart", "on-failure"}},
      {"name: x\nservices:\n  a:\n    executable: x\n    max_restarts: many\n", {"services.a.max_restarts", ":5"}},
      {"name: x\nservices:\n  a: {executable: x, backoff_factor: 0.5}\n", {"backoff_factor", "[1"}},
      {"name: x\nservices:\n  a: {executable: x, after: [b]}\n", {"services.a.after", "unknown service 'b'"}},
      {"name: x\nservices:\n  a: {executable: x, after: [b]}\n  b: {executable: y, after: [a]}\n", {"cycle", "a, b"}},
      {"name: x\nservices:\n  a: {executable: x, after: [a]}\n", {"itself"}},
      {"name: x\nservices:\n  a: {executable: \"${FLYDAR_SURELY_UNSET_VAR}\"}\n",
       {"services.a.executable", "FLYDAR_SURELY_UNSET_VAR"}},
      {"name: x\nservices:\n  a: {executable: x, env: {K: [1, 2]}}\n", {"services.a.env.K"}},
      {"name: x\nservices:\n  a: {executable: x, enabled: maybe}\n", {"services.a.enabled"}},
      {"name: x\nservices:\n  a: {executable: x, enabled: false}\n", {"no enabled service"}},
      {"name: x\nservices:\n  a b: {executable: x}\n", {"one word"}},
      {"name: x\nservices: [a, b]\n", {"'services'", "mapping"}},
      {"name: [x\n", {"YAML syntax"}},
  };
  for (const auto& c : cases) {
    const std::string e = error_of(c.yaml);
    ASSERT_FALSE(e.empty()) << "parsed without error:\n" << c.yaml;
    for (const auto& piece : c.expected) EXPECT_NE(e.find(piece), std::string::npos) << "'" << piece << "' not in: " << e;
  }
}

TEST(ServiceSet, LoadFileResolvesTheSetFolder) {
  const auto dir = std::filesystem::temp_directory_path() / ("flydar-set-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "s.yaml";
  {
    std::ofstream out(file);
    out << "name: s\ndds: {profile_template: \"${SET_DIR}/p.xml\"}\nservices:\n  a: {executable: \"${SET_DIR}/run\"}\n";
  }
  const auto set = load_service_set(file.string());
  EXPECT_EQ(set.dir, dir.string());
  EXPECT_EQ(set.dds_profile_template, (dir / "p.xml").string());
  EXPECT_EQ(set.services.at(0).executable, (dir / "run").string());
  std::filesystem::remove_all(dir);
  EXPECT_THROW(load_service_set((dir / "missing.yaml").string()), ConfigError);
}

}  // namespace
}  // namespace flydar::launch
