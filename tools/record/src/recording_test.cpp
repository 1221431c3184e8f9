#include "flydar/record/recording.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "config.hpp"
#include "flydar/common/config.hpp"
#include "flydar/mcap/reader.hpp"
#include "flydar/record/schema.hpp"

namespace flydar::record {
namespace {

std::string temp(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("flydar_record_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::vector<std::uint8_t> bytes(std::size_t n, std::uint8_t v) { return std::vector<std::uint8_t>(n, v); }

TEST(Recording, WritesChannelsWithSchemasMessagesAndMetadata) {
  RecordingConfig c;
  c.output_path = temp("basic.mcap");
  c.fsync = false;
  Recording rec(c, {{"host", "h"}, {"command_line", "flydar-record -o x"}});
  rec.add_topic("flydar/imu", "flydar::msg::ImuSample");
  rec.add_topic("flydar/rate", "flydar::msg::RateEstimate");
  EXPECT_THROW(rec.add_topic("flydar/x", "flydar::msg::Nope"), std::invalid_argument);
  for (int i = 0; i < 10; ++i)
    EXPECT_TRUE(rec.push("flydar/imu", bytes(20, static_cast<std::uint8_t>(i)), 1000 + i, 900 + i));
  EXPECT_TRUE(rec.push("flydar/rate", bytes(8, 7), 2000, 1990));
  EXPECT_FALSE(rec.push("flydar/unknown", bytes(8, 7), 2000, 1990));
  EXPECT_EQ(rec.drain(5000), 11u);
  rec.finish({{"stopped_by", "test"}});
  EXPECT_FALSE(rec.push("flydar/imu", bytes(1, 1), 1, 1));

  mcap::Reader r(c.output_path);
  ASSERT_TRUE(r.indexed());
  const mcap::Channel* imu = r.channel_by_topic("flydar/imu");
  ASSERT_NE(imu, nullptr);
  EXPECT_EQ(imu->message_encoding, "cdr");
  const mcap::Schema& s = r.schemas().at(imu->schema_id);
  EXPECT_EQ(s.name, "flydar::msg::ImuSample");
  EXPECT_EQ(s.encoding, "omgidl");
  EXPECT_EQ(std::string(s.data.begin(), s.data.end()), omgidl_schema_text("flydar::msg::ImuSample"));
  auto cursor = r.messages({{"flydar/imu"}});
  mcap::MessageView v;
  std::uint32_t k = 0;
  while (cursor.next(v)) {
    EXPECT_EQ(v.message.sequence, k);
    EXPECT_EQ(v.message.log_time, 1000u + k);
    EXPECT_EQ(v.message.publish_time, 900u + k);
    EXPECT_EQ(v.message.data, bytes(20, static_cast<std::uint8_t>(k)));
    ++k;
  }
  EXPECT_EQ(k, 10u);
  std::map<std::string, mcap::KeyValues> md;
  for (const auto& m : r.metadata()) md[m.name] = m.metadata;
  EXPECT_EQ(md.at("flydar.recording").at("host"), "h");
  EXPECT_EQ(md.at("flydar.counters").at("flydar/imu.written"), "10");
  EXPECT_EQ(md.at("flydar.counters").at("flydar/rate.received"), "1");
  EXPECT_EQ(md.at("flydar.counters").at("flydar/imu.dropped"), "0");
  EXPECT_EQ(md.at("flydar.counters").at("stopped_by"), "test");
}

TEST(Recording, AFullQueueDropsAndCountsAndTheLostAreReported) {
  RecordingConfig c;
  c.output_path = temp("drops.mcap");
  c.queue_limit_mib = 1;
  c.fsync = false;
  Recording rec(c, {});
  rec.add_topic("flydar/laser", "flydar::msg::RangeBatch");
  int accepted = 0;
  for (int i = 0; i < 30; ++i) accepted += rec.push("flydar/laser", bytes(100 * 1024, 1), i, i) ? 1 : 0;
  EXPECT_EQ(accepted, 10);  // 10 x 100 KiB fit in 1 MiB
  rec.note_lost("flydar/laser", 4);
  EXPECT_EQ(rec.drain(0), 10u);
  EXPECT_TRUE(rec.push("flydar/laser", bytes(100 * 1024, 1), 99, 99));  // room again
  rec.finish();
  const auto n = rec.counters().at("flydar/laser");
  EXPECT_EQ(n.received, 31u);
  EXPECT_EQ(n.written, 11u);
  EXPECT_EQ(n.dropped, 20u);
  EXPECT_EQ(n.lost, 4u);
  mcap::Reader r(c.output_path);
  for (const auto& m : r.metadata()) {
    if (m.name == "flydar.counters") {
      EXPECT_EQ(m.metadata.at("flydar/laser.dropped"), "20");
      EXPECT_EQ(m.metadata.at("flydar/laser.lost"), "4");
    }
  }
}

TEST(Recording, TheOpenChunkIsWrittenAfterTheFlushIntervalSoACrashLosesLittle) {
  RecordingConfig c;
  c.output_path = temp("flush.mcap");
  c.flush_interval_s = 1.0;
  c.fsync = false;
  Recording rec(c, {});
  rec.add_topic("flydar/imu", "flydar::msg::ImuSample");
  for (int i = 0; i < 5; ++i) rec.push("flydar/imu", bytes(10, 1), i, i);
  rec.drain(0);
  rec.drain(900'000'000);  // not yet
  {
    mcap::Reader unfinished(c.output_path);
    EXPECT_EQ(unfinished.statistics().message_count, 0u);
  }
  rec.drain(1'000'000'001);  // the chunk goes out
  {
    mcap::Reader unfinished(c.output_path);  // what a reader sees after a crash now
    EXPECT_FALSE(unfinished.complete());
    EXPECT_EQ(unfinished.statistics().message_count, 5u);
  }
  rec.finish();
}

TEST(RecordingConfig, TheShippedYamlLoadsAndUnknownKeysAreRejected) {
  RecordingConfig c;
  load_recording_config(std::string(FLYDAR_SOURCE_DIR) + "/tools/record/record.yaml", c);
  EXPECT_EQ(c.compression, mcap::Compression::Zstd);
  EXPECT_EQ(c.chunk_size_kib, 1024u);
  EXPECT_TRUE(c.fsync);
  const std::string bad = temp("bad.yaml");
  std::ofstream(bad) << "compression: zstd\nchunk_size: 12\n";
  try {
    load_recording_config(bad, c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "chunk_size");
  }
  std::ofstream(bad) << "compression: lz4\n";
  EXPECT_THROW(load_recording_config(bad, c), ConfigError);
}

}  // namespace
}  // namespace flydar::record
