// Every executable in build/bin named flydar-* answers --help (exit 0, a usage text), rejects an
// unknown flag with exit 2, and treats a missing --config file as a configuration error (exit 2,
// the file named on stderr). New executables are covered automatically.
#include <gtest/gtest.h>

#include <filesystem>

#include "flydar/testing/process.hpp"

using flydar::testing::ChildProcess;
using namespace std::chrono_literals;

namespace {
std::vector<std::string> executables() {
  std::vector<std::string> out;
  const auto dir = std::filesystem::path(flydar::testing::bin_path("x")).parent_path();
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (name.rfind("flydar-", 0) == 0 && e.is_regular_file()) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}
}  // namespace

TEST(CliConventions, FindsExecutables) { EXPECT_FALSE(executables().empty()); }

TEST(CliConventions, HelpExitsZeroWithUsage) {
  for (const auto& exe : executables()) {
    ChildProcess p(exe, {"--help"});
    const auto rc = p.wait(20s);
    ASSERT_TRUE(rc.has_value()) << exe << " hung on --help";
    EXPECT_EQ(*rc, 0) << exe << "\n" << p.stderr_text();
    const std::string text = p.stdout_text() + p.stderr_text();
    EXPECT_NE(text.find("Usage"), std::string::npos) << exe << " printed no usage:\n" << text;
  }
}

TEST(CliConventions, UnknownFlagExitsTwo) {
  for (const auto& exe : executables()) {
    ChildProcess p(exe, {"--no-such-flag-anywhere"});
    const auto rc = p.wait(20s);
    ASSERT_TRUE(rc.has_value()) << exe << " hung on an unknown flag";
    EXPECT_EQ(*rc, 2) << exe << "\n" << p.stderr_text();
  }
}

TEST(CliConventions, MissingConfigFileExitsTwoNamingIt) {
  const std::string missing = "/nonexistent/flydar-missing-config.yaml";
  for (const auto& exe : executables()) {
    ChildProcess p(exe, {"--config", missing});
    const auto rc = p.wait(20s);
    ASSERT_TRUE(rc.has_value()) << exe << " hung on a missing config";
    if (!rc) continue;
    EXPECT_EQ(*rc, 2) << exe << "\n" << p.stderr_text();
    EXPECT_NE((p.stderr_text() + p.stdout_text()).find(missing), std::string::npos)
        << exe << " did not name the missing file:\n" << p.stderr_text();
  }
}
