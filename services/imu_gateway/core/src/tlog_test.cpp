#include "flydar/imu_gateway/tlog.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "flydar/imu_gateway/messages.hpp"

using namespace flydar::mavlink;

namespace {
std::vector<std::uint8_t> frame(std::uint64_t t, std::uint8_t seq) {
  HighresImu m;
  m.time_usec = t;
  m.zgyro = 3.0f;
  return encode_message(m, seq);
}
}  // namespace

TEST(Tlog, RoundTripsRecordsWithBigEndianStamps) {
  std::stringstream s;
  write_tlog_record(s, 0x0001020304050607ull, frame(1, 0));
  write_tlog_record(s, 0x0001020304050608ull, encode_message(Heartbeat{}, 1, 1, 1, {.version = Version::V1}));
  write_tlog_record(s, 0x0001020304050609ull, encode_message(HighresImu{}, 2, 1, 1, {.add_signature = true}));
  const std::string bytes = s.str();
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[0]), 0x00);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[7]), 0x07);
  TlogReader r(s);
  auto a = r.next();
  auto b = r.next();
  auto c = r.next();
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->utc_us, 0x0001020304050607ull);
  EXPECT_EQ(a->frame, frame(1, 0));
  EXPECT_EQ(b->frame.size(), 6u + 9u + 2u);
  EXPECT_EQ(c->frame.size(), 10u + 1u + 2u + 13u);
  EXPECT_FALSE(r.next());
  EXPECT_EQ(r.records(), 3u);
  EXPECT_EQ(r.bytes_skipped(), 0u);
}

TEST(Tlog, ResynchronisesAfterAGarbledRecordAndCountsTheSkippedBytes) {
  std::stringstream s;
  const std::uint64_t t0 = 1700000000000000ull;
  write_tlog_record(s, t0, frame(1, 0));
  s.write("\x11\x22\x33\x44\x55", 5);  // stray bytes between records
  write_tlog_record(s, t0 + 4000, frame(2, 1));
  TlogReader r(s);
  auto a = r.next();
  auto b = r.next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(b->utc_us, t0 + 4000);
  EXPECT_EQ(b->frame, frame(2, 1));
  EXPECT_EQ(r.bytes_skipped(), 5u);
  EXPECT_FALSE(r.next());
}

TEST(Tlog, RecordCutShortAtTheEndIsSkipped) {
  std::stringstream s;
  write_tlog_record(s, 1, frame(1, 0));
  auto f = frame(2, 1);
  f.resize(10);
  write_tlog_record(s, 2, f);
  TlogReader r(s);
  EXPECT_TRUE(r.next());
  EXPECT_FALSE(r.next());
  EXPECT_EQ(r.bytes_skipped(), 18u);
}
