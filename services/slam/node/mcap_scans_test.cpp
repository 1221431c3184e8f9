// MCAP input of flydar-slam: flydar/scan samples read back in order, damaged samples counted, files
// without scans (or with another type on the topic, or not MCAP at all) refused with a clear error.
#include "mcap_scans.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ScanPubSubTypes.h"
#include "flydar/dds/convert.hpp"
#include "flydar/record/cdr.hpp"
#include "flydar/record/recording.hpp"
#include "offline.hpp"

namespace flydar::slam {
namespace {

std::string temp(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("flydar_slam_mcap_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

msg::PlanarScan scan(std::uint32_t seq) {
  msg::PlanarScan s;
  s.seq(seq);
  s.revolution(seq + 10);
  s.end_stamp(dds::to_msg_time(1'000'000'000LL + seq * 172'000'000LL));
  for (int i = 0; i < 8; ++i) {
    s.angles_rad().push_back(static_cast<float>(i) * 0.785f);
    s.ranges_m().push_back(2.0f);
    s.quality().push_back(100);
  }
  s.range_max_m(25.0f);
  return s;
}

record::RecordingConfig config(const std::string& path) {
  record::RecordingConfig c;
  c.output_path = path;
  c.fsync = false;
  return c;
}

TEST(SlamMcap, ReadsScansInOrderAndCountsUndecodableOnes) {
  const std::string path = temp("scans.mcap");
  {
    record::Recording rec(config(path), {});
    rec.add_topic("flydar/scan", "flydar::msg::PlanarScan");
    rec.add_topic("flydar/imu", "flydar::msg::ImuSample");
    for (std::uint32_t i = 0; i < 5; ++i) {
      const auto t = 2'000'000'000LL + i * 1'000'000LL;
      ASSERT_TRUE(rec.push("flydar/scan", record::to_cdr<msg::PlanarScanPubSubType>(scan(i)), t, t));
      ASSERT_TRUE(rec.push("flydar/imu", {1, 2, 3}, t, t));  // another topic: ignored
    }
    ASSERT_TRUE(rec.push("flydar/scan", {0x00, 0x01, 0x00, 0x00, 0xff}, 3'000'000'000LL, 0));  // truncated CDR
    rec.finish();
  }
  std::vector<std::uint32_t> seqs;
  std::vector<double> fractions;
  const McapScanCounters c = read_mcap_scans(
      path, [&](const msg::PlanarScan& s) { seqs.push_back(s.seq()); }, [&](double f) { fractions.push_back(f); });
  EXPECT_EQ(c.messages, 6u);
  EXPECT_EQ(c.undecodable, 1u);
  EXPECT_EQ(c.problems, 0u);
  EXPECT_EQ(seqs, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
  ASSERT_FALSE(fractions.empty());
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);

  // Through the offline runner: every decodable scan reaches the core, the damaged one is reported.
  Slam slam;
  const OfflineResult r = run_offline(path, slam);
  EXPECT_EQ(r.scans_read, 5u);
  EXPECT_EQ(r.undecodable_messages, 1u);
  EXPECT_EQ(r.counters.scans_in, 5u);
  EXPECT_NEAR(r.data_duration_s, 4 * 0.172, 1e-9);
  std::filesystem::remove(path);
}

TEST(SlamMcap, RefusesFilesWithoutScansOrWithAnotherType) {
  const std::string none = temp("none.mcap"), wrong = temp("wrong.mcap"), text = temp("text.mcap");
  {
    record::Recording rec(config(none), {});
    rec.add_topic("flydar/imu", "flydar::msg::ImuSample");
    rec.finish();
  }
  {
    record::Recording rec(config(wrong), {});
    rec.add_topic("flydar/scan", "flydar::msg::ImuSample");
    rec.finish();
  }
  std::ofstream(text) << "not an MCAP file\n";
  const auto nothing = [](const msg::PlanarScan&) {};
  try {
    read_mcap_scans(none, nothing);
    ADD_FAILURE() << "no error for a file without flydar/scan";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no flydar/scan channel"), std::string::npos) << e.what();
  }
  try {
    read_mcap_scans(wrong, nothing);
    ADD_FAILURE() << "no error for flydar/scan of another type";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("flydar::msg::ImuSample"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mcap_scans(text, nothing), std::runtime_error);
  EXPECT_THROW(read_mcap_scans(temp("missing.mcap"), nothing), std::runtime_error);
  Slam slam;
  EXPECT_THROW(run_offline(none, slam), std::runtime_error);
  std::filesystem::remove_all(std::filesystem::path(none).parent_path());
}

}  // namespace
}  // namespace flydar::slam
