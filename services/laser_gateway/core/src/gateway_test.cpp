#include "flydar/laser_gateway/gateway.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "flydar/laser_gateway/testing/fake_rplidar.hpp"
#include "flydar/laser_gateway/testing/simulated_link.hpp"

using namespace flydar::laser;
using flydar::ConfigError;
using flydar::ConfigMap;
using flydar::kNsPerMs;
namespace t = flydar::laser::testing;

namespace {
struct Rig {
  explicit Rig(GatewayConfig config = {}) : link(device), gateway(config) {}
  t::FakeRplidar device;
  t::SimulatedLink link;
  LaserGateway gateway;
  std::int64_t now = 5'000 * kNsPerMs;
  std::vector<LaserBatch> batches;
  std::uint64_t steps = 0;

  // The host reads at irregular instants, 50-150 us apart (a poll loop woken by data).
  void run_ms(int ms) {
    const std::int64_t end = now + ms * kNsPerMs;
    while (now < end) {
      now += 50'000 + static_cast<std::int64_t>((steps++ * 37'000) % 100'000);
      link.host_send(gateway.take_tx(), now);
      const auto rx = link.advance(now);
      if (!rx.empty()) gateway.on_bytes(rx, now);
      gateway.poll(now);
      for (auto& b : gateway.take_batches()) batches.push_back(std::move(b));
    }
  }
};
}  // namespace

TEST(LaserGateway, BatchesCarryIndexTimesAndEverySample) {
  Rig rig;
  rig.gateway.start(rig.now);
  rig.run_ms(3000);
  ASSERT_TRUE(rig.gateway.scanning());
  ASSERT_GT(rig.batches.size(), 50u);
  std::uint64_t expected_index = rig.batches.front().first_index;
  EXPECT_EQ(expected_index, 0u);
  double worst_us = 0.0;
  std::size_t no_return = 0, samples = 0;
  for (std::size_t b = 0; b < rig.batches.size(); ++b) {
    const LaserBatch& batch = rig.batches[b];
    EXPECT_EQ(batch.seq, b);
    ASSERT_EQ(batch.first_index, expected_index);
    ASSERT_EQ(batch.ranges_m.size(), batch.quality.size());
    expected_index += batch.ranges_m.size();
    // Skip the first second: the mapping starts from a few arrivals.
    if (batch.first_ns > rig.link.stream_start_ns() + 1'000 * kNsPerMs) {
      const double err = static_cast<double>(batch.first_ns - rig.link.sample_time_ns(batch.first_index));
      worst_us = std::max(worst_us, std::abs(err) / 1e3);
    }
    for (std::size_t k = 0; k < batch.ranges_m.size(); ++k) {
      const std::uint32_t mm = t::FakeRplidar::default_distance_mm(batch.first_index + k);
      ++samples;
      if (mm == 0) {
        ++no_return;
        ASSERT_EQ(batch.quality[k], 0);
        ASSERT_EQ(batch.ranges_m[k], 0.0f);
      } else {
        ASSERT_NEAR(static_cast<double>(batch.ranges_m[k]) * 1000.0, mm, 8.0);
      }
    }
  }
  EXPECT_GT(samples, 40000u);  // 16 kHz for ~2.9 s
  EXPECT_GT(no_return, samples / 100);  // no-return samples are kept, not dropped
  // Arrivals are up to 150 us late and a frame takes 5.2 ms to send; stamps stay within the read delay.
  EXPECT_LT(worst_us, 150.0);
  EXPECT_EQ(rig.gateway.stats().parser.bad_checksums, 0u);
}

namespace {
// Checks every batch of `rig` against the device truth: index -> distance and index -> instant.
void expect_batches_match_truth(const Rig& rig, double max_time_error_us) {
  ASSERT_FALSE(rig.batches.empty());
  for (const LaserBatch& batch : rig.batches) {
    for (std::size_t k = 0; k < batch.ranges_m.size(); ++k) {
      const std::uint32_t mm = t::FakeRplidar::default_distance_mm(batch.first_index + k);
      if (batch.quality[k] == 0) continue;  // includes samples of a capsule whose successor was lost
      ASSERT_NEAR(static_cast<double>(batch.ranges_m[k]) * 1000.0, mm, 8.0) << "index " << batch.first_index + k;
    }
    if (batch.first_ns > rig.link.stream_start_ns() + 1'000 * kNsPerMs) {
      const double err_us = static_cast<double>(batch.first_ns - rig.link.sample_time_ns(batch.first_index)) / 1e3;
      ASSERT_LT(std::abs(err_us), max_time_error_us) << "batch at index " << batch.first_index;
    }
  }
}
}  // namespace

TEST(LaserGateway, CorruptCapsulesAreCountedAndTimingHolds) {
  Rig rig;
  rig.link.tamper = [](std::uint64_t frame, std::vector<std::uint8_t>& bytes) {
    if (frame % 50 == 25) bytes[60] ^= 0x20;
  };
  rig.gateway.start(rig.now);
  rig.run_ms(3000);
  const auto stats = rig.gateway.stats();
  EXPECT_GE(stats.parser.bad_checksums, 8u);
  EXPECT_EQ(stats.parser.samples_lost, stats.parser.bad_checksums * 96);
  EXPECT_EQ(stats.stamper.gap_corrections, 0u);
  expect_batches_match_truth(rig, 150.0);
}

TEST(LaserGateway, DroppedBytesAreResolvedByTiming) {
  // Most of a capsule vanishes (an overrun): its remains look like less than half a frame, so the
  // byte count alone would say "nothing lost"; the sample clock says one capsule.
  Rig rig;
  rig.link.tamper = [](std::uint64_t frame, std::vector<std::uint8_t>& bytes) {
    if (frame % 50 == 25) bytes.erase(bytes.begin() + 10, bytes.begin() + 110);
  };
  rig.gateway.start(rig.now);
  rig.run_ms(3000);
  const auto stats = rig.gateway.stats();
  EXPECT_GE(stats.stamper.gap_corrections, 8u);
  expect_batches_match_truth(rig, 150.0);
}

TEST(LaserGateway, InsertedGarbageLosesNothing) {
  Rig rig;
  rig.link.tamper = [](std::uint64_t frame, std::vector<std::uint8_t>& bytes) {
    if (frame % 40 == 20) bytes.insert(bytes.begin(), {0xA5, 0x00, 0x13, 0xA7, 0x5F, 0x00, 0x5A});
  };
  rig.gateway.start(rig.now);
  rig.run_ms(3000);
  const auto stats = rig.gateway.stats();
  EXPECT_EQ(stats.parser.samples_lost, 0u);
  EXPECT_EQ(stats.stamper.gap_corrections, 0u);
  EXPECT_GT(stats.parser.bytes_skipped, 50u);
  expect_batches_match_truth(rig, 150.0);
}

TEST(LaserGateway, ReconnectStartsANewStreamAndBatchesResume) {
  Rig rig;
  rig.gateway.start(rig.now);
  rig.run_ms(500);
  const std::size_t before = rig.batches.size();
  ASSERT_GT(before, 5u);
  rig.link.set_connected(false);
  rig.gateway.link_lost(rig.now);
  rig.run_ms(1000);
  rig.link.set_connected(true);
  rig.gateway.start(rig.now);
  rig.run_ms(1000);
  ASSERT_GT(rig.batches.size(), before + 10);
  EXPECT_EQ(rig.gateway.stats().stamper.streams, 2u);
  // Batch times never go backwards across the reconnect.
  for (std::size_t b = 1; b < rig.batches.size(); ++b) {
    ASSERT_GT(rig.batches[b].first_ns, rig.batches[b - 1].first_ns);
  }
}

TEST(LaserGateway, ShippedConfigurationLoads) {
  const std::string path = std::string(FLYDAR_SOURCE_DIR) + "/services/laser_gateway/node/laser_gateway.yaml";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  auto map = ConfigMap::load_file(path);
  GatewayConfig c;
  load_gateway_config(map, c);
  EXPECT_EQ(c.baud, 256000u);
  EXPECT_EQ(c.client.scan_mode, ScanMode::Ultra);
  EXPECT_EQ(c.stamper.sample_rate_hz, 16000.0);
}

TEST(LaserGateway, ConfigurationErrorsNameTheKey) {
  GatewayConfig c;
  auto expect_key = [&](const std::string& yaml, const std::string& key) {
    try {
      auto map = ConfigMap::from_string(yaml, "gw.yaml");
      load_gateway_config(map, c);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_EQ(e.file(), "gw.yaml");
    }
  };
  expect_key("scan_mode: turbo\n", "scan_mode");
  expect_key("baud: fast\n", "baud");
  expect_key("sample_rate_hz: 16000\nbatch_size: 3\n", "batch_size");
  expect_key("range_min_m: 5\nrange_max_m: 2\n", "range_max_m");
  expect_key("sample_rate_hz: 0\nrange_min_m: 0.1\n", "sample_rate_hz");
}
