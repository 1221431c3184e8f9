// flydar-sim as a process: files in fast mode, exit codes, the RPLIDAR pty (requests, scan
// stream, unplug and replug), MAVLink over UDP and DDS samples.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "flydar/common/io/fd.hpp"
#include "flydar/common/io/serial.hpp"
#include "flydar/common/io/udp.hpp"
#include "flydar/dds/participant.hpp"
#include "flydar/dds/reader.hpp"
#include "flydar/dds/topics.hpp"
#include "flydar/sim/config.hpp"
#include "flydar/testing/process.hpp"

namespace flydar::sim {
namespace {

using flydar::testing::ChildProcess;
using namespace std::chrono_literals;

const std::string kSim = flydar::testing::bin_path("flydar-sim");

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t lines(const std::string& path) {
  const std::string t = slurp(path);
  return static_cast<std::size_t>(std::count(t.begin(), t.end(), '\n'));
}

TEST(SimApp, FastRunWritesEveryFile) {
  const std::string dir = flydar::testing::temp_dir("sim-files");
  ChildProcess p(kSim, {"--scenario", "hover", "--duration", "3", "--fast", "--quiet", "--mavlink", dir + "/a.tlog",
                        "--mavlink", dir + "/a.bin", "--laser", dir + "/laser.bin", "--laser-mode", "standard",
                        "--imu-csv", dir + "/imu.csv", "--truth", dir + "/truth"});
  ASSERT_EQ(p.wait(60s), 0) << p.stderr_text();
  EXPECT_EQ(lines(dir + "/imu.csv"), 1u + 600u);
  EXPECT_EQ(lines(dir + "/truth/rate.csv"), 1u + 601u);
  EXPECT_EQ(lines(dir + "/truth/pose.csv"), 1u + 601u);
  EXPECT_GT(lines(dir + "/truth/laser.csv"), 48000u);
  EXPECT_EQ(lines(dir + "/truth/trajectory.tum"), 1u + 601u);
  EXPECT_NO_THROW(load_sim_config_file(dir + "/truth/config.yaml"));

  // .tlog: [8-byte big-endian us][MAVLink 2 frame] records, times from the fixed epoch.
  const std::string tlog = slurp(dir + "/a.tlog");
  std::size_t pos = 0, records = 0;
  std::uint64_t prev_us = 0;
  while (pos + 8 < tlog.size()) {
    std::uint64_t us = 0;
    for (int i = 0; i < 8; ++i) us = (us << 8) | static_cast<std::uint8_t>(tlog[pos + static_cast<std::size_t>(i)]);
    ASSERT_EQ(static_cast<std::uint8_t>(tlog[pos + 8]), 0xFD);
    const std::size_t len = static_cast<std::uint8_t>(tlog[pos + 9]);
    EXPECT_GE(us, prev_us);
    EXPECT_GE(us, static_cast<std::uint64_t>(kDefaultStartNs / 1000));
    prev_us = us;
    pos += 8 + 12 + len;
    ++records;
  }
  EXPECT_EQ(pos, tlog.size());
  EXPECT_EQ(records, 600u + 3u);  // HIGHRES_IMU at 200 Hz + HEARTBEAT at 1 Hz
  EXPECT_EQ(slurp(dir + "/a.bin").size(), tlog.size() - 8 * records);
  // Standard nodes at 4 kHz: a 7-byte descriptor then 5 bytes per sample.
  const std::string laser = slurp(dir + "/laser.bin");
  EXPECT_EQ(laser.substr(0, 7), std::string("\xA5\x5A\x05\x00\x00\x40\x81", 7));
  EXPECT_NEAR(static_cast<double>(laser.size() - 7) / 5.0, 12000.0, 10.0);
  std::filesystem::remove_all(dir);
}

TEST(SimApp, PrintConfigAndErrors) {
  ChildProcess p(kSim, {"--print-config", "--scenario", "rig"});
  ASSERT_EQ(p.wait(20s), 0);
  EXPECT_NE(p.stdout_text().find("scenario: rig"), std::string::npos);
  EXPECT_NE(p.stdout_text().find("first_hz: 3.0"), std::string::npos);

  const std::string dir = flydar::testing::temp_dir("sim-errors");
  std::ofstream(dir + "/bad.yaml") << "gyro:\n  range_dps: 2000\n  noise: 3\n";
  ChildProcess bad(kSim, {"--config", dir + "/bad.yaml"});
  EXPECT_EQ(bad.wait(20s), 2);
  EXPECT_NE(bad.stderr_text().find("gyro.noise"), std::string::npos) << bad.stderr_text();

  std::ofstream(dir + "/wall.csv") << "0,1.5,1.5\n40,4.0,3.0\n";
  ChildProcess wall(kSim, {"--path", dir + "/wall.csv", "--fast"});
  EXPECT_EQ(wall.wait(20s), 2);
  EXPECT_NE(wall.stderr_text().find("of a wall"), std::string::npos) << wall.stderr_text();

  ChildProcess world(kSim, {"--world", "moon", "--fast"});
  EXPECT_EQ(world.wait(20s), 2);
  ChildProcess mode(kSim, {"--laser", dir + "/x.bin", "--laser-mode", "turbo", "--fast"});
  EXPECT_EQ(mode.wait(20s), 2);
  std::filesystem::remove_all(dir);
}

// A minimal host side of the RPLIDAR protocol for these tests.
struct LidarClient {
  io::Fd fd;
  explicit LidarClient(const std::string& path) : fd(::open(path.c_str(), O_RDWR | O_NOCTTY)) {
    if (fd.valid()) io::configure_serial(fd.get(), 256000, nullptr);
  }
  void send(std::vector<std::uint8_t> r) { io::write_all(fd.get(), r, 1000); }
  // Reads for `ms` milliseconds; sets closed if the device went away.
  std::string read_for(int ms, bool* closed = nullptr) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    std::uint8_t buf[4096];
    while (std::chrono::steady_clock::now() < end) {
      const auto r = io::read_some(fd.get(), buf, 20);
      if (r.status == io::IoStatus::Closed) {
        if (closed) *closed = true;
        break;
      }
      if (r.ok()) out.append(reinterpret_cast<char*>(buf), r.count);
    }
    return out;
  }
};

const std::string kHealth("\xA5\x5A\x03\x00\x00\x00\x06\x00\x00\x00", 10);

TEST(SimApp, RplidarPtyAnswersStreamsAndReplugs) {
  const std::string dir = flydar::testing::temp_dir("sim-pty");
  const std::string link = dir + "/lidar";
  ChildProcess p(kSim, {"--duration", "6", "--laser", "pty", "--laser-link", link, "--laser-unplug-at", "2.5",
                        "--laser-unplug-for", "0.5"});
  ASSERT_TRUE(p.wait_for_output("laser-pty: ", 20s)) << p.stderr_text();
  const auto t0 = std::chrono::steady_clock::now();
  {
    LidarClient c(link);
    ASSERT_TRUE(c.fd.valid());
    c.send({0xA5, 0x52});
    EXPECT_EQ(c.read_for(150), kHealth);
    // Ultra capsules: 16,000 samples/s in 132-byte capsules of 96 samples = 22,000 bytes/s.
    c.send({0xA5, 0x82, 5, 3, 0, 0, 0, 0, 0xA5 ^ 0x82 ^ 5 ^ 3});
    const std::string scan = c.read_for(1000);
    ASSERT_GT(scan.size(), 7u);
    EXPECT_EQ(scan.substr(0, 7), std::string("\xA5\x5A\x84\x00\x00\x40\x84", 7));
    EXPECT_NEAR(static_cast<double>(scan.size()), 22000.0, 4000.0);
    // The unplug at 2.5 s: the client sees the device disappear.
    bool closed = false;
    c.read_for(4000, &closed);
    EXPECT_TRUE(closed);
  }
  // Plugged in again behind the same link: answers as a fresh (idle) device.
  std::this_thread::sleep_until(t0 + 2800ms);
  bool answered = false;
  for (int attempt = 0; attempt < 20 && !answered; ++attempt) {
    LidarClient c(link);
    if (c.fd.valid()) {
      c.send({0xA5, 0x52});
      answered = c.read_for(200) == kHealth;
    }
    if (!answered) std::this_thread::sleep_for(100ms);
  }
  EXPECT_TRUE(answered);
  EXPECT_EQ(p.wait(20s), 0) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("1 unplugs"), std::string::npos) << p.stderr_text();
  std::filesystem::remove_all(dir);
}

TEST(SimApp, MavlinkOverUdp) {
  auto sock = io::UdpSocket::bind({"127.0.0.1", 0});
  ASSERT_TRUE(sock);
  const std::string url = "udp://127.0.0.1:" + std::to_string(sock->local_port());
  ChildProcess p(kSim, {"--duration", "2", "--mavlink", url, "--scaled-imu", "50"});
  std::map<int, int> count;
  int last_seq = -1, seq_errors = 0;
  std::uint8_t buf[512];
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < end) {
    const auto r = sock->receive(buf, 200);
    if (r.status == io::IoStatus::Timeout && !p.running()) break;
    if (!r.ok()) continue;
    ASSERT_EQ(buf[0], 0xFD);
    ASSERT_EQ(r.count, 12u + buf[1]);  // one whole frame per datagram
    if (last_seq >= 0 && buf[4] != static_cast<std::uint8_t>(last_seq + 1)) ++seq_errors;
    last_seq = buf[4];
    ++count[buf[7] | (buf[8] << 8) | (buf[9] << 16)];
  }
  EXPECT_EQ(p.wait(5s), 0) << p.stderr_text();
  EXPECT_NEAR(count[105], 400, 10);  // loopback may drop a few under load, never reorder
  EXPECT_NEAR(count[26], 100, 5);
  EXPECT_GE(count[0], 2);
  EXPECT_LE(seq_errors, 3);
}

TEST(SimApp, DdsSamples) {
  const int domain = flydar::testing::unique_domain();
  dds::ParticipantOptions po;
  po.name = "sim-test";
  po.domain = domain;
  dds::Participant part(po);
  dds::Reader<msg::ImuSample> imu(part, topics::kImu);
  dds::Reader<msg::RangeBatch> laser(part, topics::kLaser);
  dds::Reader<msg::TruthRate> truth(part, topics::kTruthRate);
  ChildProcess p(kSim, {"--duration", "4", "--dds"}, {{"FLYDAR_DDS_DOMAIN", std::to_string(domain)}});
  std::vector<msg::ImuSample> imus;
  std::vector<msg::RangeBatch> batches;
  std::vector<msg::TruthRate> rates;
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < end) {
    imu.take(imus);
    laser.take(batches);
    truth.take(rates);
    if (!p.running()) {
      std::this_thread::sleep_for(300ms);
      imu.take(imus), laser.take(batches), truth.take(rates);
      break;
    }
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(p.wait(10s), 0) << p.stderr_text();
  // Discovery takes a moment: most of the 800 samples arrive, in order.
  EXPECT_GT(imus.size(), 400u);
  for (std::size_t i = 1; i < imus.size(); ++i) ASSERT_GT(imus[i].seq(), imus[i - 1].seq());
  ASSERT_FALSE(imus.empty());
  EXPECT_EQ(imus.back().source(), msg::IMU_SOURCE_SIMULATOR);
  ASSERT_GT(batches.size(), 50u);
  EXPECT_EQ(batches[1].ranges_m().size(), 400u);
  EXPECT_EQ(batches[1].first_index(), batches[0].first_index() + 400);
  EXPECT_GT(rates.size(), 400u);
}

// In front of the gateways the simulator publishes only the truth: flydar/imu and flydar/laser
// belong to the gateways, and a second writer there would interleave two streams.
TEST(SimApp, DdsTruthOnlyLeavesTheDeviceTopicsToTheGateways) {
  const int domain = flydar::testing::unique_domain();
  dds::ParticipantOptions po;
  po.name = "sim-test";
  po.domain = domain;
  dds::Participant part(po);
  dds::Reader<msg::ImuSample> imu(part, topics::kImu);
  dds::Reader<msg::RangeBatch> laser(part, topics::kLaser);
  dds::Reader<msg::TruthRate> truth(part, topics::kTruthRate);
  ChildProcess p(kSim, {"--duration", "3", "--dds", "--dds-truth-only"}, {{"FLYDAR_DDS_DOMAIN", std::to_string(domain)}});
  std::vector<msg::ImuSample> imus;
  std::vector<msg::RangeBatch> batches;
  std::vector<msg::TruthRate> rates;
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < end && p.running()) {
    imu.take(imus), laser.take(batches), truth.take(rates);
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);
  imu.take(imus), laser.take(batches), truth.take(rates);
  EXPECT_EQ(p.wait(10s), 0) << p.stderr_text();
  EXPECT_GT(rates.size(), 200u);
  EXPECT_TRUE(imus.empty());
  EXPECT_TRUE(batches.empty());
}

TEST(SimApp, DdsTruthOnlyNeedsDds) {
  ChildProcess p(kSim, {"--duration", "1", "--dds-truth-only"});
  EXPECT_EQ(p.wait(10s), 2) << p.stderr_text();
}

}  // namespace
}  // namespace flydar::sim
