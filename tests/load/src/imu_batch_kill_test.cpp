// kill -9 under the onboard settings (deploy/sets/onboard.yaml: the IMU gateway publishes
// flydar/imu_batch, reading every 20 ms): the IMU gateway and the rate estimator are restarted by
// the launcher and flydar/rate (tracking) and flydar/scan resume. Same target and margins as
// tests/fault kill_restart_test.cpp (2 s target, printed; 6 s asserted for a loaded CI machine).
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <thread>

#include "batch_monitor.hpp"
#include "flydar/common/time.hpp"
#include "flydar/fault/live_set.hpp"

namespace flydar::load {
namespace {

using namespace std::chrono_literals;

std::optional<std::int64_t> wait_for_batch_after(const BatchMonitor& m, std::int64_t after_ns,
                                                 std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto s = m.stats();
    if (s.last_arrival_ns > after_ns) return s.last_arrival_ns;
    std::this_thread::sleep_for(2ms);
  }
  return std::nullopt;
}

TEST(ImuBatchKill, GatewayAndEstimatorRestartAndTheirConsumersResume) {
  const int domain = flydar::testing::unique_domain();
  fault::SetOptions o;
  o.dir = flydar::testing::temp_dir("imu-batch-kill");
  o.domain = domain;
  o.imu_rate_hz = 1000;
  o.hover_s = 30;
  o.service_args["imu-gateway"] = {"--publish", "batches", "--read-period-ms", "20"};
  fault::TopicMonitor monitor(domain);
  BatchMonitor batches(domain);
  fault::LiveSet set(o);
  ASSERT_TRUE(monitor.wait_for_message_after("flydar/rate", 0, 30s)) << set.launcher().stdout_text();
  ASSERT_TRUE(monitor.wait_for_message_after("flydar/scan", monotonic_now_ns(), 10s)) << set.launcher().stdout_text();
  EXPECT_EQ(monitor.stats("flydar/imu").messages, 0u) << "the gateway should publish batches only";

  std::printf("%-15s %11s %14s %16s\n", "killed", "restart_ms", "output_ms", "consumer_ms");
  for (const char* victim : {"imu-gateway", "rate-estimator"}) {
    SCOPED_TRACE(victim);
    const bool gateway = std::string(victim) == "imu-gateway";
    const auto pid = set.pid_of(victim);
    ASSERT_TRUE(pid);
    const int starts = set.starts_of(victim);
    const std::int64_t t_kill = monotonic_now_ns();
    ASSERT_EQ(::kill(*pid, SIGKILL), 0);
    const auto new_pid = set.wait_for_start(victim, starts, 5s);
    const std::int64_t t_start = monotonic_now_ns();
    ASSERT_TRUE(new_pid) << "not restarted:\n" << set.launcher().stdout_text();
    const auto t_output = gateway ? wait_for_batch_after(batches, t_start, 10s)
                                  : monitor.wait_for_message_after("flydar/rate", t_start, 10s);
    ASSERT_TRUE(t_output) << "its output did not come back";
    const auto t_consumer = monitor.wait_for_message_after(gateway ? "flydar/rate" : "flydar/scan", *t_output, 10s);
    ASSERT_TRUE(t_consumer) << "its consumer did not come back";
    const double consumer_ms = static_cast<double>(*t_consumer - t_kill) * 1e-6;
    std::printf("%-15s %11.0f %14.0f %16.0f%s\n", victim, static_cast<double>(t_start - t_kill) * 1e-6,
                static_cast<double>(*t_output - t_kill) * 1e-6, consumer_ms,
                consumer_ms <= 2000 ? "" : "   (over the 2 s target)");
    EXPECT_LT(consumer_ms, 6000.0);
    std::this_thread::sleep_for(1s);
  }
  EXPECT_EQ(batches.stats().seq_gaps, 0u) << "samples lost between batches outside the kills";
  EXPECT_TRUE(set.launcher().running()) << "the set stopped: " << set.launcher().stdout_text();
}

}  // namespace
}  // namespace flydar::load
