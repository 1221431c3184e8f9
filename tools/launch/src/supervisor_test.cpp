// The supervisor runs real child processes (/bin/sh scripts) and is checked through its report,
// its terminal output and its log files.
#include "flydar/launch/supervisor.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "flydar/common/config.hpp"

namespace flydar::launch {
namespace {
namespace fs = std::filesystem;

class SupervisorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("flydar-supervisor-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  RunReport run(const std::string& yaml, double duration_s = 0) {
    ServiceSet set = parse_service_set(yaml, "test.yaml", dir_.string(),
                                       chain({{"DIR", dir_.string()}}, {}));
    SupervisorOptions o;
    o.log_dir = (dir_ / "logs").string();
    o.duration_s = duration_s;
    o.terminal = &terminal_;
    Supervisor s(std::move(set), o);
    return s.run();
  }
  std::string file(const std::string& name) const {
    std::ifstream in(dir_ / "logs" / name);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static const ServiceReport& service(const RunReport& r, const std::string& name) {
    for (const auto& s : r.services) {
      if (s.name == name) return s;
    }
    throw std::runtime_error("no service " + name);
  }
  fs::path dir_;
  std::ostringstream terminal_;
};

TEST_F(SupervisorTest, PrefixesOutputAndWritesPerServiceLogs) {
  const auto r = run(R"(
name: t
services:
  talker: {executable: /bin/sh, args: [-c, "echo hello; echo oops >&2; printf 'no newline'"]}
)");
  const std::string out = terminal_.str();
  EXPECT_NE(out.find("[talker] hello\n"), std::string::npos) << out;
  EXPECT_NE(out.find("[talker] oops\n"), std::string::npos) << out;
  EXPECT_NE(out.find("[talker] no newline\n"), std::string::npos) << out;
  const std::string log = file("talker.log");
  EXPECT_NE(log.find("hello\noops\nno newline\n"), std::string::npos) << log;
  EXPECT_NE(file("launch.log").find("started talker"), std::string::npos);
  EXPECT_EQ(service(r, "talker").state, ServiceState::Exited);
  EXPECT_EQ(service(r, "talker").last_exit, "exit 0");
  EXPECT_EQ(r.stop_reason, "all services ended");
  EXPECT_EQ(r.exit_code(), 0);
  EXPECT_NE(out.find("flydar-launch: ok"), std::string::npos);
}

TEST_F(SupervisorTest, RestartsACrashingServiceWithBackOffThenGivesUp) {
  const auto r = run(R"(
name: t
services:
  crasher:
    executable: /bin/sh
    args: [-c, "echo run; kill -SEGV $$$$"]
    max_restarts: 3
    backoff_initial_s: 0.01
    backoff_max_s: 0.05
)");
  const auto& s = service(r, "crasher");
  EXPECT_EQ(s.starts, 4);
  EXPECT_EQ(s.restarts, 3);
  EXPECT_EQ(s.state, ServiceState::GaveUp);
  EXPECT_EQ(s.last_exit, "signal 11 (SEGV)");
  EXPECT_EQ(r.exit_code(), 1);
  const std::string launch = file("launch.log");
  EXPECT_NE(launch.find("restart 1 of 3 in 0.01 s"), std::string::npos) << launch;
  EXPECT_NE(launch.find("restart 2 of 3 in 0.02 s"), std::string::npos) << launch;
  EXPECT_NE(launch.find("restart 3 of 3 in 0.04 s"), std::string::npos) << launch;
  EXPECT_NE(launch.find("gave up after 3"), std::string::npos) << launch;
}

TEST_F(SupervisorTest, ARestartedServiceRecovers) {
  // Fails on its first run only (a marker file remembers), then exits cleanly.
  const auto r = run(R"(
name: t
services:
  flaky:
    executable: /bin/sh
    args: [-c, "if [ -e ${DIR}/ran ]; then echo second; exit 0; fi; touch ${DIR}/ran; echo first; exit 3"]
    backoff_initial_s: 0.01
)");
  const auto& s = service(r, "flaky");
  EXPECT_EQ(s.starts, 2);
  EXPECT_EQ(s.restarts, 1);
  EXPECT_EQ(s.state, ServiceState::Exited);
  EXPECT_EQ(r.exit_code(), 0);
  const std::string log = file("flaky.log");
  EXPECT_NE(log.find("first"), std::string::npos);
  EXPECT_NE(log.find("ended: exit 3"), std::string::npos);
  EXPECT_NE(log.find("second"), std::string::npos);
}

TEST_F(SupervisorTest, StopsWithSigtermAndKillsWhatIgnoresIt) {
  const auto r = run(R"(
name: t
stop_grace_s: 0.3
services:
  polite: {executable: /bin/sleep, args: ["30"]}
  stubborn: {executable: /bin/sh, args: [-c, "trap '' TERM; echo armed; while true; do sleep 0.05; done"]}
)",
                     0.5);
  EXPECT_EQ(r.stop_reason, "duration 0.5 s");
  EXPECT_EQ(service(r, "polite").state, ServiceState::Stopped);
  EXPECT_EQ(service(r, "polite").last_exit, "signal 15 (TERM)");
  EXPECT_EQ(service(r, "stubborn").state, ServiceState::Killed);
  EXPECT_EQ(service(r, "stubborn").last_exit, "signal 9 (KILL)");
  EXPECT_EQ(r.exit_code(), 1);  // a service that ignores SIGTERM is a failure
  EXPECT_LT(r.elapsed_s, 10.0);
}

TEST_F(SupervisorTest, StartsInDependencyOrderAndBlocksOnAFailedDependency) {
  const auto r = run(R"(
name: t
services:
  consumer: {executable: /bin/sh, args: [-c, "echo consumer"], after: [producer]}
  producer: {executable: /bin/sh, args: [-c, "echo producer; sleep 0.3"], ready_s: 0.1}
  broken: {executable: /bin/sh, args: [-c, "exit 1"], restart: never}
  orphan: {executable: /bin/sh, args: [-c, "echo never"], after: [broken]}
)");
  const std::string launch = file("launch.log");
  const auto p = launch.find("started producer"), c = launch.find("started consumer");
  ASSERT_NE(p, std::string::npos);
  ASSERT_NE(c, std::string::npos);
  EXPECT_LT(p, c) << launch;
  EXPECT_EQ(service(r, "consumer").state, ServiceState::Exited);
  EXPECT_EQ(service(r, "broken").state, ServiceState::Failed);
  EXPECT_EQ(service(r, "orphan").state, ServiceState::Blocked);
  EXPECT_EQ(service(r, "orphan").starts, 0);
  EXPECT_EQ(r.exit_code(), 1);
}

TEST_F(SupervisorTest, AFiniteServiceEndsTheSet) {
  const auto r = run(R"(
name: t
services:
  daemon: {executable: /bin/sleep, args: ["30"]}
  job: {executable: /bin/sh, args: [-c, "sleep 0.2; echo done"], stop_set_on_exit: true}
)");
  EXPECT_EQ(r.stop_reason, "job ended");
  EXPECT_EQ(service(r, "job").state, ServiceState::Exited);
  EXPECT_EQ(service(r, "daemon").state, ServiceState::Stopped);
  EXPECT_EQ(r.exit_code(), 0);
}

TEST_F(SupervisorTest, RendersTheProfileTemplatePerServiceAndPassesTheEnvironment) {
  {
    std::ofstream t(dir_ / "profile.xml");
    t << "<identity>${FLYDAR_SERVICE}</identity><server>${SERVER:-none}</server>\n";
  }
  const auto r = run(R"(
name: t
dds: {profile_template: profile.xml}
services:
  a:
    executable: /bin/sh
    args: [-c, "cat $$FASTRTPS_DEFAULT_PROFILES_FILE; echo env=$$FLYDAR_SERVICE/$$EXTRA"]
    identity: slam
    env: {SERVER: 10.77.0.1, EXTRA: x}
  b: {executable: /bin/sh, args: [-c, "echo profile=$${FASTRTPS_DEFAULT_PROFILES_FILE:-unset}"], use_dds_profile: false}
)");
  const std::string out = terminal_.str();
  EXPECT_NE(out.find("[a] <identity>slam</identity><server>10.77.0.1</server>"), std::string::npos) << out;
  EXPECT_NE(out.find("[a] env=slam/x"), std::string::npos) << out;
  EXPECT_NE(out.find("[b] profile=unset"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir_ / "logs" / "dds" / "a.xml"));
  EXPECT_EQ(r.exit_code(), 0);
}

TEST_F(SupervisorTest, RequestStopEndsARunningSet) {
  ServiceSet set = parse_service_set("name: t\nservices:\n  s: {executable: /bin/sleep, args: [\"30\"]}\n", "t.yaml",
                                     dir_.string());
  SupervisorOptions o;
  o.log_dir = (dir_ / "logs").string();
  o.terminal = &terminal_;
  Supervisor s(std::move(set), o);
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    s.request_stop();
  });
  const auto r = s.run();
  stopper.join();
  EXPECT_EQ(r.stop_reason, "stop requested");
  EXPECT_EQ(service(r, "s").state, ServiceState::Stopped);
  EXPECT_EQ(r.exit_code(), 0);
}

TEST_F(SupervisorTest, MissingExecutableOrBadTemplateFailsBeforeStartingAnything) {
  EXPECT_THROW(run("name: t\nservices:\n  a: {executable: flydar-surely-not-installed}\n"), ConfigError);
  {
    std::ofstream t(dir_ / "bad.xml");
    t << "${FLYDAR_SURELY_UNSET}\n";
  }
  try {
    run("name: t\ndds: {profile_template: bad.xml}\nservices:\n  a: {executable: /bin/true}\n");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("FLYDAR_SURELY_UNSET"), std::string::npos) << e.what();
  }
  EXPECT_EQ(terminal_.str().find("started"), std::string::npos);
}

TEST_F(SupervisorTest, AProfileNamingMissingSecurityFilesFailsBeforeStartingAnything) {
  {
    std::ofstream t(dir_ / "secure.xml");
    t << "<value>file://${SEC:-" << (dir_ / "nothing-here").string() << "}/ca/identity_ca.pem</value>\n";
  }
  try {
    run("name: t\ndds: {profile_template: secure.xml}\nservices:\n  a: {executable: /bin/true}\n");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing-here/ca/identity_ca.pem"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("make-security.sh"), std::string::npos) << e.what();
  }
  EXPECT_EQ(terminal_.str().find("started"), std::string::npos);
}

TEST(ResolveExecutable, LooksNextToTheLauncherThenInPath) {
  EXPECT_EQ(resolve_executable("/bin/sh", ""), "/bin/sh");
  EXPECT_FALSE(resolve_executable("sh", "").empty());
  EXPECT_EQ(resolve_executable("/nonexistent/x", ""), "");
  EXPECT_EQ(resolve_executable("sh", "/bin"), "/bin/sh");
}

}  // namespace
}  // namespace flydar::launch
