#include "flydar/laser_gateway/client.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "flydar/common/time.hpp"
#include "flydar/laser_gateway/testing/fake_rplidar.hpp"
#include "flydar/laser_gateway/testing/simulated_link.hpp"

using namespace flydar::laser;
using flydar::kNsPerMs;
namespace t = flydar::laser::testing;

namespace {
// Client and emulated device over a simulated 256000-baud link, stepped every millisecond.
struct Session {
  explicit Session(ClientConfig config = {}, t::FakeRplidar::Options options = {})
      : device(options), link(device), client(config) {}
  t::FakeRplidar device;
  t::SimulatedLink link;
  RplidarClient client;
  std::int64_t now = 1'000 * kNsPerMs;
  std::vector<IndexedSample> samples;
  std::vector<ClientEvent> events;

  void step() {
    now += kNsPerMs;
    link.host_send(client.take_tx(), now);
    const auto rx = link.advance(now);
    if (!rx.empty()) client.on_bytes(rx, now);
    client.poll(now);
    auto& s = client.samples();
    samples.insert(samples.end(), s.begin(), s.end());
    s.clear();
    for (auto& e : client.take_events()) events.push_back(std::move(e));
  }
  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) step();
  }
  std::size_t count(std::uint8_t cmd) const {
    const auto c = device.commands();
    return static_cast<std::size_t>(std::count(c.begin(), c.end(), cmd));
  }
};
constexpr std::uint8_t kStop = 0x25, kReset = 0x40, kScan = 0x20, kExpress = 0x82, kHealth = 0x52, kInfo = 0x50,
                       kRate = 0x59;
}  // namespace

TEST(RplidarClient, StartsAnUltraStreamAfterStopHealthAndInfo) {
  Session s;
  s.client.start(s.now);
  s.run_ms(200);
  EXPECT_EQ(s.client.state(), ClientState::Scanning);
  const auto cmds = s.device.commands();
  ASSERT_GE(cmds.size(), 4u);
  EXPECT_EQ(cmds[0], kStop);
  EXPECT_EQ(cmds[1], kHealth);
  EXPECT_EQ(cmds[2], kInfo);
  EXPECT_EQ(cmds[3], kExpress);
  EXPECT_EQ(s.device.format(), FrameFormat::CapsuleUltra);
  ASSERT_TRUE(s.client.device_info());
  EXPECT_EQ(s.client.device_info()->model, 0x61);
  ASSERT_TRUE(s.client.device_health());
  // About 16 samples per ms once scanning (minus the start-up and one held capsule).
  EXPECT_GT(s.samples.size(), 2500u);
  for (std::size_t i = 1; i < s.samples.size(); ++i) ASSERT_EQ(s.samples[i].index, s.samples[i - 1].index + 1);
}

TEST(RplidarClient, StandardAndExpressModesSendTheirRequests) {
  ClientConfig standard;
  standard.scan_mode = ScanMode::Standard;
  Session a(standard);
  a.client.start(a.now);
  a.run_ms(100);
  EXPECT_EQ(a.client.state(), ClientState::Scanning);
  EXPECT_EQ(a.count(kScan), 1u);
  EXPECT_EQ(a.device.format(), FrameFormat::Standard);

  ClientConfig express;
  express.scan_mode = ScanMode::Express;
  Session b(express);
  b.client.start(b.now);
  b.run_ms(100);
  EXPECT_EQ(b.client.state(), ClientState::Scanning);
  EXPECT_EQ(b.device.format(), FrameFormat::CapsuleLegacy);
  // Legacy capsules carry 32 samples in 84 bytes: at 256000 baud the line holds ~9,750 samples/s.
  EXPECT_GT(b.samples.size(), 500u);
}

TEST(RplidarClient, SampleRateQueryIsOptionalForTheDevice) {
  ClientConfig c;
  c.query_sample_rate = true;
  Session s(c);
  s.client.start(s.now);
  s.run_ms(100);
  ASSERT_TRUE(s.client.sample_period_us());
  EXPECT_EQ(*s.client.sample_period_us(), 62.0);
  EXPECT_EQ(s.count(kRate), 1u);

  t::FakeRplidar::Options mute;
  mute.answers_sample_rate = false;
  Session q(c, mute);
  q.client.start(q.now);
  q.run_ms(3000);
  EXPECT_EQ(q.client.state(), ClientState::Scanning);  // went on without the answer
  EXPECT_FALSE(q.client.sample_period_us());
  EXPECT_EQ(q.count(kRate), 1u + static_cast<std::size_t>(c.request_retries));
}

TEST(RplidarClient, HealthErrorResetsTheDeviceThenRecovers) {
  t::FakeRplidar::Options bad;
  bad.health = HealthStatus::Error;
  bad.health_error_code = 0x8001;
  Session s({}, bad);
  s.client.start(s.now);
  s.run_ms(50);
  EXPECT_EQ(s.client.state(), ClientState::Resetting);
  EXPECT_EQ(s.count(kReset), 1u);
  s.device.options().health = HealthStatus::Good;  // the reset cured it
  s.run_ms(1200);
  EXPECT_EQ(s.client.state(), ClientState::Scanning);
  EXPECT_EQ(s.client.stats().health_errors, 1u);
  EXPECT_GT(s.samples.size(), 1000u);
}

TEST(RplidarClient, PersistentHealthErrorAsksForAReconnect) {
  t::FakeRplidar::Options bad;
  bad.health = HealthStatus::Error;
  Session s({}, bad);
  s.client.start(s.now);
  s.run_ms(5000);
  EXPECT_TRUE(s.client.wants_reconnect());
  EXPECT_EQ(s.count(kReset), 2u);  // restarts_before_reconnect = 2
  EXPECT_EQ(s.client.stats().reconnect_requests, 1u);
}

TEST(RplidarClient, HealthWarningIsReportedAndScanningGoesOn) {
  t::FakeRplidar::Options warn;
  warn.health = HealthStatus::Warning;
  Session s({}, warn);
  s.client.start(s.now);
  s.run_ms(100);
  EXPECT_EQ(s.client.state(), ClientState::Scanning);
  EXPECT_EQ(s.client.stats().health_warnings, 1u);
  const bool warned = std::any_of(s.events.begin(), s.events.end(),
                                  [](const ClientEvent& e) { return e.level == ClientEvent::Level::Warn; });
  EXPECT_TRUE(warned);
}

TEST(RplidarClient, MuteDeviceIsRetriedResetThenGivenUp) {
  t::FakeRplidar::Options mute;
  mute.answers = false;
  Session s({}, mute);
  s.client.start(s.now);
  s.run_ms(10000);
  EXPECT_TRUE(s.client.wants_reconnect());
  // Each round: STOP + GET_HEALTH, retried twice, then a RESET; two RESETs before giving up.
  EXPECT_EQ(s.count(kReset), 2u);
  EXPECT_EQ(s.count(kHealth), 9u);
  EXPECT_GE(s.client.stats().timeouts, 9u);
  // After a reconnect the session starts over.
  s.device.options().answers = true;
  s.client.start(s.now);
  s.run_ms(200);
  EXPECT_EQ(s.client.state(), ClientState::Scanning);
}

TEST(RplidarClient, SilentDeviceIsRestartedAndResumes) {
  Session s;
  s.client.start(s.now);
  s.run_ms(200);
  ASSERT_EQ(s.client.state(), ClientState::Scanning);
  s.link.set_connected(false);  // bytes vanish both ways
  s.run_ms(700);
  EXPECT_EQ(s.client.stats().silent_restarts, 1u);
  EXPECT_NE(s.client.state(), ClientState::Scanning);
  s.link.set_connected(true);
  s.run_ms(1500);
  EXPECT_EQ(s.client.state(), ClientState::Scanning);
  EXPECT_GE(s.client.stats().streams, 2u);
}

TEST(RplidarClient, SilenceBeyondRestartsAsksForReconnect) {
  Session s;
  s.client.start(s.now);
  s.run_ms(200);
  s.link.set_connected(false);
  s.run_ms(20000);
  EXPECT_TRUE(s.client.wants_reconnect());
}

TEST(RplidarClient, StopSendsStopAndGoesIdle) {
  Session s;
  s.client.start(s.now);
  s.run_ms(100);
  s.client.stop();
  s.run_ms(10);
  EXPECT_EQ(s.client.state(), ClientState::Idle);
  EXPECT_FALSE(s.device.scanning());
}
