#include "flydar/launch/restart.hpp"

#include <gtest/gtest.h>

#include <csignal>

#include "flydar/common/time.hpp"

namespace flydar::launch {
namespace {

constexpr ExitStatus kCrash{true, SIGSEGV};
constexpr ExitStatus kFail{false, 3};
constexpr ExitStatus kClean{false, 0};

RestartPolicy policy(RestartMode mode) {
  RestartPolicy p;
  p.mode = mode;
  p.max_restarts = 4;
  p.backoff_initial_s = 0.5;
  p.backoff_factor = 2.0;
  p.backoff_max_s = 3.0;
  p.healthy_run_s = 10.0;
  return p;
}

TEST(RestartTracker, BackOffDoublesUpToTheCapThenGivesUp) {
  RestartTracker t(policy(RestartMode::OnFailure));
  std::int64_t now = 0;
  std::vector<double> delays;
  for (int k = 0; k < 6; ++k) {
    const auto d = t.on_exit(now, now + s_to_ns(1.0), kCrash);  // each run lasts 1 s: never healthy
    now += s_to_ns(5.0);
    if (!d.restart) {
      EXPECT_NE(d.reason.find("gave up after 4"), std::string::npos) << d.reason;
      break;
    }
    delays.push_back(ns_to_s(d.delay_ns));
  }
  EXPECT_EQ(delays, (std::vector<double>{0.5, 1.0, 2.0, 3.0}));
  EXPECT_TRUE(t.gave_up());
  EXPECT_EQ(t.restarts(), 4);
  EXPECT_FALSE(t.on_exit(0, 1, kCrash).restart);  // stays given up
}

TEST(RestartTracker, AHealthyRunResetsTheBackOff) {
  RestartTracker t(policy(RestartMode::OnFailure));
  EXPECT_DOUBLE_EQ(ns_to_s(t.on_exit(0, s_to_ns(1), kFail).delay_ns), 0.5);
  EXPECT_DOUBLE_EQ(ns_to_s(t.on_exit(0, s_to_ns(1), kFail).delay_ns), 1.0);
  EXPECT_EQ(t.consecutive(), 2);
  // Ran 20 s (>= healthy_run_s 10 s) before failing: the back-off starts over.
  const auto d = t.on_exit(s_to_ns(100), s_to_ns(120), kFail);
  EXPECT_TRUE(d.restart);
  EXPECT_DOUBLE_EQ(ns_to_s(d.delay_ns), 0.5);
  EXPECT_EQ(t.consecutive(), 1);
  EXPECT_EQ(t.restarts(), 3);
  // So a service that crashes rarely is restarted far more often than max_restarts.
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(t.on_exit(0, s_to_ns(11), kCrash).restart);
  EXPECT_EQ(t.restarts(), 13);
}

TEST(RestartTracker, OnFailureEndsOnACleanExit) {
  RestartTracker t(policy(RestartMode::OnFailure));
  const auto d = t.on_exit(0, s_to_ns(1), kClean);
  EXPECT_FALSE(d.restart);
  EXPECT_EQ(d.reason, "clean exit");
  EXPECT_EQ(t.restarts(), 0);
}

TEST(RestartTracker, AlwaysRestartsCleanExitsToo) {
  RestartTracker t(policy(RestartMode::Always));
  EXPECT_TRUE(t.on_exit(0, s_to_ns(1), kClean).restart);
  EXPECT_TRUE(t.on_exit(0, s_to_ns(1), kCrash).restart);
  EXPECT_EQ(t.restarts(), 2);
}

TEST(RestartTracker, NeverRestarts) {
  RestartTracker t(policy(RestartMode::Never));
  const auto d = t.on_exit(0, s_to_ns(1), kCrash);
  EXPECT_FALSE(d.restart);
  EXPECT_NE(d.reason.find("never"), std::string::npos);
  EXPECT_EQ(t.restarts(), 0);
}

TEST(RestartTracker, ZeroMaxRestartsGivesUpAtOnce) {
  auto p = policy(RestartMode::Always);
  p.max_restarts = 0;
  RestartTracker t(p);
  EXPECT_FALSE(t.on_exit(0, s_to_ns(1), kCrash).restart);
  EXPECT_TRUE(t.gave_up());
}

TEST(ExitStatus, Describes) {
  EXPECT_EQ(kClean.describe(), "exit 0");
  EXPECT_TRUE(kClean.success());
  EXPECT_FALSE(kFail.success());
  EXPECT_EQ((ExitStatus{true, SIGKILL}).describe(), "signal 9 (KILL)");
}

TEST(RestartMode, ParsesAndPrints) {
  RestartMode m = RestartMode::Never;
  ASSERT_TRUE(parse_restart_mode("always", m));
  EXPECT_EQ(m, RestartMode::Always);
  ASSERT_TRUE(parse_restart_mode("on-failure", m));
  EXPECT_STREQ(to_string(m), "on-failure");
  EXPECT_FALSE(parse_restart_mode("sometimes", m));
}

}  // namespace
}  // namespace flydar::launch
