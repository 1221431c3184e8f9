#include "flydar/imu_gateway/parser.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string_view>

#include "flydar/imu_gateway/crc.hpp"
#include "flydar/imu_gateway/messages.hpp"

using namespace flydar::mavlink;

namespace {

using Bytes = std::vector<std::uint8_t>;

HighresImu sample_highres(std::uint64_t t) {
  HighresImu m;
  m.time_usec = t;
  m.xacc = 0.1f;
  m.yacc = -0.2f;
  m.zacc = -9.81f;
  m.zgyro = 34.5f;
  m.xmag = 0.21f;
  m.ymag = -0.05f;
  m.zmag = 0.4f;
  m.temperature = 41.5f;
  m.fields_updated = 0x1FF;
  return m;
}

std::vector<Frame> parse_all(const Bytes& bytes, Parser& parser, std::size_t chunk = 0) {
  std::vector<Frame> out;
  auto on = [&](const Frame& f) { out.push_back(f); };
  if (chunk == 0) {
    parser.feed(bytes, on);
  } else {
    for (std::size_t i = 0; i < bytes.size(); i += chunk) {
      parser.feed(std::span<const std::uint8_t>(bytes).subspan(i, std::min(chunk, bytes.size() - i)), on);
    }
  }
  parser.flush(on);
  return out;
}

void append(Bytes& a, const Bytes& b) { a.insert(a.end(), b.begin(), b.end()); }

}  // namespace

TEST(Crc, MatchesTheCrc16Mcrf4xxCheckValue) {
  // Standard check value of CRC-16/MCRF4XX over "123456789".
  constexpr std::string_view s = "123456789";
  const auto crc = crc_accumulate(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
  EXPECT_EQ(crc, 0x6F91);
}

TEST(Parser, HeartbeatFrameMatchesAHandComputedV1Frame) {
  // A PX4 heartbeat (MAV_TYPE_QUADROTOR=2, MAV_AUTOPILOT_PX4=12), MAVLink 1, seq 0, sys 1, comp 1.
  Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 12;
  hb.base_mode = 0x51;
  hb.system_status = 3;
  const Bytes frame = encode_message(hb, 0, 1, 1, {.version = Version::V1});
  ASSERT_EQ(frame.size(), 6u + 9u + 2u);
  EXPECT_EQ(frame[0], 0xFE);
  EXPECT_EQ(frame[1], 9);
  EXPECT_EQ(frame[5], 0);  // msgid
  // Checksum computed independently here: over len..payload, then CRC_EXTRA 50.
  std::uint16_t crc = kCrcInit;
  for (std::size_t i = 1; i < 15; ++i) crc = crc_accumulate(frame[i], crc);
  crc = crc_accumulate(50, crc);
  EXPECT_EQ(frame[15], crc & 0xFF);
  EXPECT_EQ(frame[16], crc >> 8);

  Parser p;
  auto frames = parse_all(frame, p);
  ASSERT_EQ(frames.size(), 1u);
  const auto d = decode_heartbeat(frames[0]);
  EXPECT_EQ(d.type, 2);
  EXPECT_EQ(d.autopilot, 12);
  EXPECT_EQ(d.base_mode, 0x51);
  EXPECT_EQ(d.mavlink_version, 3);
}

TEST(Parser, DecodesEveryMessageTypeInV1AndV2) {
  for (Version v : {Version::V1, Version::V2}) {
    Bytes stream;
    ScaledImu s;
    s.time_boot_ms = 123456;
    s.xacc = -12;
    s.zgyro = 32000;
    s.xmag = 210;
    s.ymag = -55;
    s.temperature = 4150;
    RawImu r;
    r.time_usec = 987654321;
    r.zgyro = -31000;
    r.zmag = 400;
    r.id = 0;
    r.temperature = 3999;
    append(stream, encode_message(sample_highres(1000), 7, 1, 1, {.version = v}));
    append(stream, encode_message(s, 8, 1, 1, {.version = v}));
    append(stream, encode_message(r, 9, 1, 1, {.version = v}));
    append(stream, encode_message(Heartbeat{}, 10, 1, 1, {.version = v}));
    Parser p;
    auto frames = parse_all(stream, p);
    ASSERT_EQ(frames.size(), 4u) << "version " << int(v);
    EXPECT_EQ(frames[0].version, v);
    EXPECT_EQ(frames[0].msgid, kMsgHighresImu);
    EXPECT_EQ(frames[0].seq, 7);
    const auto h = decode_highres_imu(frames[0]);
    EXPECT_EQ(h.time_usec, 1000u);
    EXPECT_FLOAT_EQ(h.zacc, -9.81f);
    EXPECT_FLOAT_EQ(h.zgyro, 34.5f);
    EXPECT_FLOAT_EQ(h.ymag, -0.05f);
    EXPECT_FLOAT_EQ(h.temperature, 41.5f);
    EXPECT_EQ(h.fields_updated, 0x1FF);
    const auto sd = decode_scaled_imu(frames[1]);
    EXPECT_EQ(sd.time_boot_ms, 123456u);
    EXPECT_EQ(sd.xacc, -12);
    EXPECT_EQ(sd.zgyro, 32000);
    EXPECT_EQ(sd.ymag, -55);
    // MAVLink 1 carries no extension fields: they read as zero.
    EXPECT_EQ(sd.temperature, v == Version::V1 ? 0 : 4150);
    const auto rd = decode_raw_imu(frames[2]);
    EXPECT_EQ(rd.time_usec, 987654321u);
    EXPECT_EQ(rd.zgyro, -31000);
    EXPECT_EQ(rd.zmag, 400);
    EXPECT_EQ(rd.temperature, v == Version::V1 ? 0 : 3999);
    EXPECT_EQ(frames[3].msgid, kMsgHeartbeat);
    EXPECT_EQ(p.stats().frames, 4u);
    EXPECT_EQ(p.stats().bytes_discarded, 0u);
    EXPECT_EQ(p.stats().crc_errors, 0u);
  }
}

TEST(Parser, ZeroFillsTruncatedV2Payloads) {
  HighresImu m;  // mostly zeros: the sender truncates it to its first non-zero tail
  m.time_usec = 5;
  const Bytes frame = encode_message(m, 0);
  EXPECT_EQ(frame[1], 1);  // only the first payload byte is on the wire
  EXPECT_EQ(frame.size(), 10u + 1u + 2u);
  Parser p;
  auto frames = parse_all(frame, p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].wire_len, 1);
  const auto d = decode_highres_imu(frames[0]);
  EXPECT_EQ(d.time_usec, 5u);
  EXPECT_EQ(d.zgyro, 0.0f);
  EXPECT_EQ(d.fields_updated, 0);
}

TEST(Parser, SkipsTheSignatureOfSignedFrames) {
  Bytes stream = encode_message(sample_highres(1), 0, 1, 1, {.add_signature = true});
  append(stream, encode_message(sample_highres(2), 1));
  Parser p;
  auto frames = parse_all(stream, p);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(frames[0].signed_frame);
  EXPECT_FALSE(frames[1].signed_frame);
  EXPECT_EQ(decode_highres_imu(frames[1]).time_usec, 2u);
  EXPECT_EQ(p.stats().signed_frames, 1u);
  EXPECT_EQ(p.stats().bytes_discarded, 0u);
}

TEST(Parser, ResynchronisesAfterGarbageWithoutLosingFrames) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), count(0, 40);
  Bytes stream;
  std::uint64_t garbage = 0;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    const int g = count(rng);
    for (int k = 0; k < g; ++k) {
      // Plenty of false start markers among the garbage.
      std::uint8_t b = static_cast<std::uint8_t>(byte(rng));
      if (k % 7 == 0) b = (k % 2) ? kMagicV2 : kMagicV1;
      stream.push_back(b);
    }
    garbage += static_cast<std::uint64_t>(g);
    append(stream, encode_message(sample_highres(static_cast<std::uint64_t>(i)), static_cast<std::uint8_t>(i), 1, 1,
                                  {.version = (i % 3 == 0) ? Version::V1 : Version::V2}));
  }
  for (std::size_t chunk : {std::size_t{0}, std::size_t{1}, std::size_t{17}}) {
    Parser p;
    auto frames = parse_all(stream, p, chunk);
    ASSERT_EQ(frames.size(), static_cast<std::size_t>(n)) << "chunk " << chunk;
    for (int i = 0; i < n; ++i) EXPECT_EQ(decode_highres_imu(frames[static_cast<std::size_t>(i)]).time_usec, static_cast<std::uint64_t>(i));
    // Garbage is discarded, or (rarely) taken for a frame of some unknown message.
    EXPECT_EQ(p.stats().bytes_discarded + p.stats().unknown_bytes, garbage);
  }
}

TEST(Parser, CorruptedFrameIsCountedAndTheNextOneSurvives) {
  Bytes bad = encode_message(sample_highres(1), 0);
  bad[20] ^= 0x10;  // flip one payload bit
  Bytes stream = bad;
  append(stream, encode_message(sample_highres(2), 1));
  Parser p;
  auto frames = parse_all(stream, p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(decode_highres_imu(frames[0]).time_usec, 2u);
  EXPECT_EQ(p.stats().crc_errors, 1u);
  EXPECT_EQ(p.stats().bytes_discarded, bad.size());
}

TEST(Parser, TruncatedFrameFollowedByAGoodFrame) {
  // A frame cut short (a lost radio packet tail) immediately followed by a complete one: the
  // cut frame's length field reaches into the next frame, whose start must still be found.
  for (Version v : {Version::V1, Version::V2}) {
    Bytes cut = encode_message(sample_highres(1), 0, 1, 1, {.version = v});
    cut.resize(cut.size() - 9);
    Bytes stream = cut;
    append(stream, encode_message(sample_highres(2), 1, 1, 1, {.version = v}));
    append(stream, encode_message(sample_highres(3), 2, 1, 1, {.version = v}));
    Parser p;
    auto frames = parse_all(stream, p, 5);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(decode_highres_imu(frames[0]).time_usec, 2u);
    EXPECT_EQ(decode_highres_imu(frames[1]).time_usec, 3u);
    EXPECT_EQ(p.stats().crc_errors, 1u);
    EXPECT_EQ(p.stats().bytes_discarded, cut.size());
  }
}

TEST(Parser, IncompleteFrameAtEndOfStreamIsDiscardedOnFlush) {
  Bytes stream = encode_message(sample_highres(1), 0);
  Bytes tail = encode_message(sample_highres(2), 1);
  tail.resize(12);
  append(stream, tail);
  Parser p;
  auto frames = parse_all(stream, p);
  EXPECT_EQ(frames.size(), 1u);
  EXPECT_EQ(p.stats().bytes_discarded, 12u);
  EXPECT_EQ(p.buffered(), 0u);
}

TEST(Parser, V1LengthThatTheMessageCannotHaveIsRejectedAtOnce) {
  // HIGHRES_IMU over MAVLink 1 must carry 62 or 63 bytes; 20 is impossible.
  Bytes payload = encode_payload(sample_highres(1));
  payload.resize(20);
  Bytes stream = encode_frame(kMsgHighresImu, 93, payload, 0, 1, 1, {.version = Version::V1});
  append(stream, encode_message(sample_highres(2), 1, 1, 1, {.version = Version::V1}));
  Parser p;
  auto frames = parse_all(stream, p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(decode_highres_imu(frames[0]).time_usec, 2u);
  EXPECT_GE(p.stats().length_errors, 1u);
}

TEST(Parser, CountsSequenceGapsPerSender) {
  Bytes stream;
  // Sender A (1,1): 0,1,2,5,6 -> 2 missing; sender B (2,1): 10,11,13 -> 1 missing; interleaved.
  const std::pair<int, int> order[] = {{1, 0}, {2, 10}, {1, 1}, {2, 11}, {1, 2}, {1, 5}, {2, 13}, {1, 6}};
  for (auto [sys, seq] : order) {
    append(stream, encode_message(sample_highres(static_cast<std::uint64_t>(seq)), static_cast<std::uint8_t>(seq),
                                  static_cast<std::uint8_t>(sys), 1));
  }
  // Wrap-around 255 -> 0 is not a gap.
  append(stream, encode_message(Heartbeat{}, 255, 3, 1));
  append(stream, encode_message(Heartbeat{}, 0, 3, 1));
  Parser p;
  parse_all(stream, p);
  EXPECT_EQ(p.sequence_gaps(1, 1), 2u);
  EXPECT_EQ(p.sequence_gaps(2, 1), 1u);
  EXPECT_EQ(p.sequence_gaps(3, 1), 0u);
  EXPECT_EQ(p.stats().sequence_gaps, 3u);
}

TEST(Parser, UnknownMessagesBetweenKnownOnesAreSkippedWhole) {
  // ATTITUDE (30) is not decoded by the gateway; its payload contains false start markers.
  Bytes attitude(28, kMagicV2);
  Bytes stream = encode_message(sample_highres(1), 0);
  append(stream, encode_frame(30, 39, attitude, 1, 1, 1));
  append(stream, encode_message(sample_highres(2), 2));
  append(stream, encode_frame(30, 39, attitude, 3, 1, 1));  // last in the stream
  Parser p;
  auto frames = parse_all(stream, p, 3);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(decode_highres_imu(frames[1]).time_usec, 2u);
  EXPECT_EQ(p.stats().unknown_frames, 2u);
  EXPECT_EQ(p.stats().bytes_discarded, 0u);
  EXPECT_EQ(p.stats().sequence_gaps, 0u);
}

TEST(Parser, UnsupportedIncompatFlagsMakeAFrameUnreadable) {
  Bytes bad = encode_message(sample_highres(1), 0);
  bad[2] = 0x02;  // an incompat flag this implementation does not understand
  Bytes stream = bad;
  append(stream, encode_message(sample_highres(2), 1));
  Parser p;
  auto frames = parse_all(stream, p);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(decode_highres_imu(frames[0]).time_usec, 2u);
  EXPECT_EQ(p.stats().unsupported_flags, 1u);
}
