// kill -9 of each onboard service of a running set under flydar-launch: the launcher restarts
// it, its output topic comes back and so does its consumer's (rate estimator -> flydar/rate
// tracking again; laser gateway, rate estimator, scan assembler -> flydar/scan). The target is
// 2 s from the kill to the consumer's first useful message; the assertion allows 6 s for a
// loaded CI machine and the measured figures are printed.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <thread>

#include "flydar/common/time.hpp"
#include "flydar/fault/live_set.hpp"

namespace flydar::fault {
namespace {

using namespace std::chrono_literals;

struct Victim {
  const char* service;
  const char* output;    // its own topic
  const char* consumer;  // the topic of the service that consumes it (or its own, at the end of the chain)
};

TEST(FaultKill, EveryOnboardServiceIsRestartedAndItsConsumersResume) {
  const int domain = flydar::testing::unique_domain();
  SetOptions o;
  o.dir = flydar::testing::temp_dir("fault-kill");
  o.domain = domain;
  o.hover_s = 35;
  TopicMonitor monitor(domain);
  LiveSet set(o);
  // Steady state: tracking rate estimates and scans flowing.
  ASSERT_TRUE(monitor.wait_for_message_after("flydar/rate", 0, 30s)) << set.launcher().stdout_text();
  ASSERT_TRUE(monitor.wait_for_message_after("flydar/scan", monotonic_now_ns(), 10s)) << set.launcher().stdout_text();

  const Victim victims[] = {{"imu-gateway", "flydar/imu", "flydar/rate"},
                            {"rate-estimator", "flydar/rate", "flydar/scan"},
                            {"laser-gateway", "flydar/laser", "flydar/scan"},
                            {"scan-assembler", "flydar/scan", "flydar/scan"}};
  std::printf("%-15s %11s %14s %16s\n", "killed", "restart_ms", "output_ms", "consumer_ms");
  for (const Victim& v : victims) {
    SCOPED_TRACE(v.service);
    const auto pid = set.pid_of(v.service);
    ASSERT_TRUE(pid);
    const int starts = set.starts_of(v.service);
    const std::int64_t t_kill = monotonic_now_ns();
    ASSERT_EQ(::kill(*pid, SIGKILL), 0);
    const auto new_pid = set.wait_for_start(v.service, starts, 5s);
    const std::int64_t t_start = monotonic_now_ns();
    ASSERT_TRUE(new_pid) << "not restarted:\n" << set.launcher().stdout_text();
    EXPECT_NE(*new_pid, *pid);
    const auto t_output = monitor.wait_for_message_after(v.output, t_start, 10s);
    ASSERT_TRUE(t_output) << v.output << " did not come back";
    const auto t_consumer = monitor.wait_for_message_after(v.consumer, *t_output, 10s);
    ASSERT_TRUE(t_consumer) << v.consumer << " did not come back";
    const double restart_ms = static_cast<double>(t_start - t_kill) * 1e-6;
    const double output_ms = static_cast<double>(*t_output - t_kill) * 1e-6;
    const double consumer_ms = static_cast<double>(*t_consumer - t_kill) * 1e-6;
    std::printf("%-15s %11.0f %14.0f %16.0f%s\n", v.service, restart_ms, output_ms, consumer_ms,
                consumer_ms <= 2000 ? "" : "   (over the 2 s target)");
    EXPECT_LT(consumer_ms, 6000.0);
    std::this_thread::sleep_for(1s);  // settle before the next fault
  }
  EXPECT_TRUE(set.launcher().running()) << "the set stopped: " << set.launcher().stdout_text();
}

}  // namespace
}  // namespace flydar::fault
