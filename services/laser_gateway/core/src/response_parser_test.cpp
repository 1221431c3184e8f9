#include "flydar/laser_gateway/response_parser.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "flydar/laser_gateway/testing/fake_rplidar.hpp"

using namespace flydar::laser;
using Bytes = std::vector<std::uint8_t>;
namespace t = flydar::laser::testing;

namespace {
std::uint32_t truth_mm(std::uint64_t i) { return t::FakeRplidar::default_distance_mm(i); }

// Descriptor + `frames` frames of `format` whose sample i has distance truth_mm(i).
Bytes stream_bytes(FrameFormat format, std::size_t frames, std::vector<std::size_t>* frame_starts = nullptr) {
  const auto head = encode_descriptor({static_cast<std::uint32_t>(frame_size(format)), 1, answer_type_of(format)});
  Bytes out(head.begin(), head.end());
  const std::size_t spf = samples_per_frame(format);
  for (std::size_t f = 0; f < frames; ++f) {
    if (frame_starts) frame_starts->push_back(out.size());
    const std::uint64_t i0 = f * spf;
    Bytes frame;
    if (format == FrameFormat::Standard) {
      frame = t::encode_standard_node(false, 30, static_cast<double>(i0) * 0.1, truth_mm(i0));
    } else {
      std::vector<std::uint32_t> d(spf);
      for (std::size_t k = 0; k < spf; ++k) d[k] = truth_mm(i0 + k);
      frame = t::encode_capsule(format, static_cast<double>(f) * 2.0, f == 0, d, truth_mm(i0 + spf));
    }
    out.insert(out.end(), frame.begin(), frame.end());
  }
  return out;
}

// Every emitted sample has the distance its index says (within the format's code step).
void expect_samples_match_truth(const std::vector<IndexedSample>& samples, double tol_mm) {
  for (const IndexedSample& s : samples) {
    if (s.sample.quality == 0 && truth_mm(s.index) != 0) continue;  // undecodable: marked no return
    ASSERT_NEAR(static_cast<double>(s.sample.range_m) * 1000.0, truth_mm(s.index), tol_mm) << "index " << s.index;
  }
}
}  // namespace

TEST(ResponseParser, SingleResponsesFedByteByByte) {
  Bytes in{'R', 'P', '\r', '\n'};  // leading text (a reset banner) is skipped
  const Bytes health = t::response(AnswerType::DeviceHealth, Bytes{0x01, 0x05, 0x00});
  const Bytes rate = t::response(AnswerType::SampleRate, Bytes{0xFA, 0x00, 0x3E, 0x00});
  in.insert(in.end(), health.begin(), health.end());
  in.insert(in.end(), rate.begin(), rate.end());
  ResponseParser p;
  for (std::uint8_t b : in) p.feed(std::span(&b, 1));
  ASSERT_EQ(p.responses().size(), 2u);
  EXPECT_EQ(p.responses()[0].type, 0x06);
  EXPECT_EQ(p.responses()[0].payload, (Bytes{0x01, 0x05, 0x00}));
  EXPECT_EQ(p.responses()[1].type, 0x15);
  EXPECT_EQ(p.stats().bytes_skipped, 4u);
  EXPECT_EQ(p.stats().responses, 2u);
}

TEST(ResponseParser, MalformedDescriptorsAreCountedAndSkipped) {
  Bytes in{0xA5, 0x5A, 0x07, 0x00, 0x00, 0x00, 0x42};                 // unknown type
  const Bytes wrong_size{0xA5, 0x5A, 0x09, 0x00, 0x00, 0x40, 0x81};   // standard stream with size 9
  in.insert(in.end(), wrong_size.begin(), wrong_size.end());
  const Bytes health = t::response(AnswerType::DeviceHealth, Bytes{0x00, 0x00, 0x00});
  in.insert(in.end(), health.begin(), health.end());
  ResponseParser p;
  p.feed(in);
  ASSERT_EQ(p.responses().size(), 1u);
  EXPECT_EQ(p.stats().bad_descriptors, 2u);
  EXPECT_FALSE(p.stream_format());
}

TEST(ResponseParser, StandardStreamGivesConsecutiveIndexes) {
  ResponseParser p;
  p.feed(stream_bytes(FrameFormat::Standard, 200));
  ASSERT_EQ(p.stream_format(), FrameFormat::Standard);
  ASSERT_EQ(p.samples().size(), 200u);
  for (std::size_t i = 0; i < 200; ++i) ASSERT_EQ(p.samples()[i].index, i);
  expect_samples_match_truth(p.samples(), 0.25);
  EXPECT_EQ(p.acquired(), 200u);
  EXPECT_EQ(p.samples()[50].sample.quality, 0);  // truth 0: no return, kept
}

TEST(ResponseParser, StandardStreamResyncsAfterCorruptAndLostBytes) {
  std::vector<std::size_t> starts;
  Bytes in = stream_bytes(FrameFormat::Standard, 300, &starts);
  // Node 200 loses 2 bytes (the rest of it is discarded); node 100 gets both start bits set.
  in.erase(in.begin() + static_cast<std::ptrdiff_t>(starts[200]), in.begin() + static_cast<std::ptrdiff_t>(starts[200] + 2));
  in[starts[100]] |= 0x03;
  ResponseParser p;
  p.feed(in);
  EXPECT_EQ(p.samples().size(), 298u);
  EXPECT_EQ(p.stats().samples_lost, 2u);
  EXPECT_EQ(p.stats().resyncs, 2u);
  EXPECT_EQ(p.stats().bad_nodes, 2u);
  ASSERT_EQ(p.gaps().size(), 2u);
  EXPECT_EQ(p.gaps()[0].slot, 101u);
  EXPECT_EQ(p.gaps()[0].lost_frames, 1u);
  EXPECT_EQ(p.gaps()[0].position, 100u);
  expect_samples_match_truth(p.samples(), 0.25);
  EXPECT_EQ(p.acquired(), 300u);
}

TEST(ResponseParser, StandardStreamRegainsSyncAfterRandomGarbage) {
  std::vector<std::size_t> starts;
  Bytes in = stream_bytes(FrameFormat::Standard, 400, &starts);
  std::mt19937 rng(7);
  Bytes garbage(61);
  for (auto& b : garbage) b = static_cast<std::uint8_t>(rng());
  in.insert(in.begin() + static_cast<std::ptrdiff_t>(starts[200]), garbage.begin(), garbage.end());
  ResponseParser p;
  p.feed(in);
  // Garbage may pass the 3 check bits of a node now and then (1 in 64 with the look-ahead), but
  // the parser must be back in step within a few nodes and stay there.
  std::size_t wrong = 0;
  for (const IndexedSample& s : p.samples()) {
    if (s.index < 200 && std::abs(static_cast<double>(s.sample.range_m) * 1000.0 - truth_mm(s.index)) > 0.25) ++wrong;
  }
  EXPECT_EQ(wrong, 0u);
  ASSERT_GE(p.samples().size(), 395u);
  // The last 190 samples are the stream's last 190 nodes, in order (index offset by the estimate).
  const std::size_t n = p.samples().size();
  const std::int64_t offset = static_cast<std::int64_t>(p.samples()[n - 1].index) - 399;
  EXPECT_LE(std::abs(offset), 12);
  for (std::size_t k = n - 190; k < n; ++k) {
    const auto true_index = static_cast<std::uint64_t>(static_cast<std::int64_t>(p.samples()[k].index) - offset);
    ASSERT_NEAR(static_cast<double>(p.samples()[k].sample.range_m) * 1000.0, truth_mm(true_index), 0.25);
  }
}

TEST(ResponseParser, UltraStreamHoldsOneCapsuleForItsSuccessor) {
  ResponseParser p;
  p.feed(stream_bytes(FrameFormat::CapsuleUltra, 10));
  ASSERT_EQ(p.stream_format(), FrameFormat::CapsuleUltra);
  EXPECT_EQ(p.samples().size(), 9u * 96u);
  EXPECT_EQ(p.acquired(), 960u);
  p.flush();
  ASSERT_EQ(p.samples().size(), 960u);
  for (std::size_t i = 0; i < 960; ++i) ASSERT_EQ(p.samples()[i].index, i);
  expect_samples_match_truth(p.samples(), 8.0);
  EXPECT_EQ(p.stats().samples_undecodable, 1u);  // the flushed capsule's last sample
}

TEST(ResponseParser, CorruptCapsuleIsCountedAndIndexesSkipItsSlots) {
  std::vector<std::size_t> starts;
  Bytes in = stream_bytes(FrameFormat::CapsuleUltra, 12, &starts);
  in[starts[4] + 50] ^= 0x10;
  ResponseParser p;
  p.feed(in);
  p.flush();
  EXPECT_EQ(p.stats().bad_checksums, 1u);
  EXPECT_EQ(p.stats().samples_lost, 96u);
  EXPECT_EQ(p.samples().size(), 11u * 96u);
  for (const IndexedSample& s : p.samples()) ASSERT_TRUE(s.index < 4 * 96 || s.index >= 5 * 96);
  expect_samples_match_truth(p.samples(), 8.0);
  // Capsule 3 lost its successor: its last sample is reported as no return, not guessed.
  EXPECT_EQ(p.stats().samples_undecodable, 2u);
}

TEST(ResponseParser, DroppedAndInsertedBytesInACapsuleStream) {
  std::vector<std::size_t> starts;
  Bytes in = stream_bytes(FrameFormat::CapsuleLegacy, 12, &starts);
  // 7 garbage bytes between capsules 8 and 9 (no sample lost), 10 bytes missing from capsule 3.
  const Bytes garbage{0x00, 0xA5, 0x11, 0xFF, 0x5A, 0x42, 0x00};
  in.insert(in.begin() + static_cast<std::ptrdiff_t>(starts[9]), garbage.begin(), garbage.end());
  in.erase(in.begin() + static_cast<std::ptrdiff_t>(starts[3] + 20), in.begin() + static_cast<std::ptrdiff_t>(starts[3] + 30));
  ResponseParser p;
  p.feed(in);
  p.flush();
  EXPECT_EQ(p.stats().samples_lost, 32u);
  EXPECT_EQ(p.samples().size(), 11u * 32u);
  expect_samples_match_truth(p.samples(), 0.5);
  EXPECT_EQ(p.samples().back().index, 12u * 32u - 1);
}

TEST(ResponseParser, ByteByByteEqualsBulk) {
  for (FrameFormat format : {FrameFormat::Standard, FrameFormat::CapsuleLegacy, FrameFormat::CapsuleUltra,
                             FrameFormat::CapsuleDense}) {
    const Bytes in = stream_bytes(format, 20);
    ResponseParser bulk, single;
    bulk.feed(in);
    for (std::uint8_t b : in) single.feed(std::span(&b, 1));
    ASSERT_EQ(bulk.samples().size(), single.samples().size()) << format_name(format);
    for (std::size_t i = 0; i < bulk.samples().size(); ++i) {
      ASSERT_EQ(bulk.samples()[i].index, single.samples()[i].index);
      ASSERT_EQ(bulk.samples()[i].sample.range_m, single.samples()[i].sample.range_m);
    }
  }
}

TEST(ResponseParser, NewDescriptorInsideAStreamStartsANewStream) {
  Bytes in = stream_bytes(FrameFormat::CapsuleUltra, 5);
  const Bytes again = stream_bytes(FrameFormat::CapsuleUltra, 3);
  in.insert(in.end(), again.begin(), again.end());
  ResponseParser p;
  p.feed(in);
  EXPECT_EQ(p.stream_number(), 2u);
  // First stream: 5 capsules (the last flushed by the new descriptor); second: 2 held back.
  ASSERT_EQ(p.samples().size(), 7u * 96u);
  EXPECT_EQ(p.samples()[5 * 96 - 1].stream, 1u);
  EXPECT_EQ(p.samples()[5 * 96].stream, 2u);
  EXPECT_EQ(p.samples()[5 * 96].index, 0u);
  EXPECT_EQ(p.acquired(), 3u * 96u);
}

TEST(ResponseParser, ResetDropsPartialInput) {
  Bytes in = stream_bytes(FrameFormat::Standard, 10);
  in.erase(in.end() - 2, in.end());  // the last two bytes of the stream never arrive
  ResponseParser p;
  p.feed(in);
  p.reset();
  EXPECT_FALSE(p.stream_format());
  const Bytes health = t::response(AnswerType::DeviceHealth, Bytes{0x00, 0x00, 0x00});
  p.feed(health);
  EXPECT_EQ(p.responses().size(), 1u);
}

TEST(ResponseParser, RandomBytesNeverCrashOrGrowWithoutBound) {
  std::mt19937 rng(11);
  ResponseParser p;
  Bytes chunk(977);
  for (int round = 0; round < 200; ++round) {
    for (auto& b : chunk) b = static_cast<std::uint8_t>(rng());
    // Sprinkle plausible headers so every state gets visited.
    chunk[rng() % chunk.size()] = 0xA5;
    p.feed(chunk);
    p.samples().clear();
    p.responses().clear();
  }
  EXPECT_EQ(p.stats().bytes, 200u * 977u);
  EXPECT_GT(p.stats().bytes_skipped, 0u);
}
