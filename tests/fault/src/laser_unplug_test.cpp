// The laser disappears and comes back in a running set: flydar-sim closes its RPLIDAR pty at
// t = 12 s and opens a new one behind the same link 1 s later (--laser-unplug-at/-for). The laser
// gateway must notice, reopen the device, restart the scan, and flydar/laser and flydar/scan must
// resume without a restart of any service. Prints the outage as seen on both topics.
#include <gtest/gtest.h>

#include <cstdio>
#include <thread>

#include "flydar/common/time.hpp"
#include "flydar/fault/live_set.hpp"

namespace flydar::fault {
namespace {

using namespace std::chrono_literals;

TEST(FaultLaserUnplug, GatewayReopensTheDeviceAndScansResume) {
  const int domain = flydar::testing::unique_domain();
  SetOptions o;
  o.dir = flydar::testing::temp_dir("fault-unplug");
  o.domain = domain;
  o.hover_s = 12;
  o.sim_args = {"--laser-unplug-at", "12", "--laser-unplug-for", "1"};
  TopicMonitor monitor(domain);
  LiveSet set(o);
  ASSERT_TRUE(monitor.wait_for_message_after("flydar/scan", 0, 30s)) << set.launcher().stdout_text();

  // Find the outage: the longest silence on flydar/laser while the sim is unplugged.
  std::int64_t last = monitor.stats("flydar/laser").last_arrival_ns, silent_from = 0, silent_ns = 0;
  const std::int64_t deadline = monotonic_now_ns() + 25 * kNsPerSec;
  while (monotonic_now_ns() < deadline) {
    std::this_thread::sleep_for(5ms);
    const std::int64_t now_last = monitor.stats("flydar/laser").last_arrival_ns;
    if (now_last != last) {
      if (now_last - last > silent_ns) {
        silent_ns = now_last - last;
        silent_from = last;
      }
      last = now_last;
      if (silent_ns > 500 * kNsPerMs) break;  // the outage is over: laser data flows again
    }
  }
  ASSERT_GT(silent_ns, 500 * kNsPerMs) << "no laser outage seen (was the device unplugged?)";
  const auto scan_back = monitor.wait_for_message_after("flydar/scan", silent_from + silent_ns, 10s);
  ASSERT_TRUE(scan_back) << "flydar/scan did not resume";
  const double laser_gap_s = ns_to_s(silent_ns);
  const double scan_gap_s = ns_to_s(*scan_back - silent_from);
  std::printf("laser unplugged 1.0 s: flydar/laser silent %.2f s, flydar/scan back %.2f s after the last laser batch\n",
              laser_gap_s, scan_gap_s);
  EXPECT_LT(laser_gap_s, 3.0);  // 1 s unplugged + reconnect interval (0.5 s) + device start
  EXPECT_LT(scan_gap_s, 4.0);
  EXPECT_EQ(set.starts_of("laser-gateway"), 1) << "the gateway was restarted instead of reconnecting";
}

}  // namespace
}  // namespace flydar::fault
