#include "flydar/laser_gateway/frames.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "flydar/laser_gateway/testing/fake_rplidar.hpp"

using namespace flydar::laser;
using Bytes = std::vector<std::uint8_t>;
namespace t = flydar::laser::testing;

namespace {
// Builds a capsule from its header fields and body, computing the checksum here (independently of
// the library): XOR of every byte after the two sync bytes.
Bytes capsule(std::uint16_t start_q6, bool start_flag, const Bytes& body) {
  Bytes f(4 + body.size(), 0);
  f[2] = static_cast<std::uint8_t>(start_q6 & 0xFF);
  f[3] = static_cast<std::uint8_t>(((start_q6 >> 8) & 0x7F) | (start_flag ? 0x80 : 0));
  std::copy(body.begin(), body.end(), f.begin() + 4);
  std::uint8_t cs = 0;
  for (std::size_t i = 2; i < f.size(); ++i) cs ^= f[i];
  f[0] = static_cast<std::uint8_t>(0xA0 | (cs & 0xF));
  f[1] = static_cast<std::uint8_t>(0x50 | (cs >> 4));
  return f;
}
void put_u32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
std::uint32_t ultra_word(std::uint32_t major, int p1, int p2) {
  return (major & 0xFFF) | ((static_cast<std::uint32_t>(p1) & 0x3FF) << 12) | ((static_cast<std::uint32_t>(p2) & 0x3FF) << 22);
}
}  // namespace

TEST(StandardNode, HandEncodedNodeDecodes) {
  // S = 1, quality 15: 15 << 2 | 0b01 = 0x3D. Angle 90 deg = 5760 q6 -> (5760 << 1) | 1 = 0x2D01.
  // Distance 1234.5 mm = 4938 q2 = 0x134A.
  const std::uint8_t node[5] = {0x3D, 0x01, 0x2D, 0x4A, 0x13};
  EXPECT_TRUE(standard_node_valid(node));
  EXPECT_TRUE(standard_node_start(node));
  const Sample s = decode_standard_node(node);
  EXPECT_FLOAT_EQ(s.range_m, 1.2345f);
  EXPECT_EQ(s.quality, 60);
  EXPECT_FLOAT_EQ(s.angle_deg, 90.0f);
}

TEST(StandardNode, StartBitsMustDifferAndCheckBitMustBeSet) {
  const std::uint8_t both[5] = {0x3F, 0x01, 0x2D, 0x4A, 0x13};
  const std::uint8_t neither[5] = {0x3C, 0x01, 0x2D, 0x4A, 0x13};
  const std::uint8_t no_check[5] = {0x3E, 0x00, 0x2D, 0x4A, 0x13};
  EXPECT_FALSE(standard_node_valid(both));
  EXPECT_FALSE(standard_node_valid(neither));
  EXPECT_FALSE(standard_node_valid(no_check));
}

TEST(StandardNode, ZeroDistanceIsNoReturnWithQualityZero) {
  const std::uint8_t node[5] = {0x3E, 0x01, 0x00, 0x00, 0x00};
  const Sample s = decode_standard_node(node);
  EXPECT_EQ(s.range_m, 0.0f);
  EXPECT_EQ(s.quality, 0);
}

TEST(VarBitScale, BandEdges) {
  EXPECT_EQ(decode_varbitscale(0).mm, 0u);
  EXPECT_EQ(decode_varbitscale(511).mm, 511u);
  EXPECT_EQ(decode_varbitscale(511).level, 0u);
  EXPECT_EQ(decode_varbitscale(512).mm, 512u);
  EXPECT_EQ(decode_varbitscale(512).level, 1u);
  EXPECT_EQ(decode_varbitscale(513).mm, 514u);
  EXPECT_EQ(decode_varbitscale(1279).mm, 2046u);
  EXPECT_EQ(decode_varbitscale(1280).mm, 2048u);
  EXPECT_EQ(decode_varbitscale(1280).level, 2u);
  EXPECT_EQ(decode_varbitscale(1792).mm, 4096u);
  EXPECT_EQ(decode_varbitscale(3328).mm, 16384u);
  EXPECT_EQ(decode_varbitscale(3328).level, 4u);
  EXPECT_EQ(decode_varbitscale(4095).mm, kUltraMaxDistanceMm);
}

TEST(UltraCapsule, HandEncodedCabinsDecode) {
  Bytes body;
  put_u32(body, ultra_word(1000, 3, -2));   // major 1000 -> 512 + 488 * 2 = 1488 mm (step 2)
  put_u32(body, ultra_word(100, 511, 5));   // major 100 mm (step 1); p1 = 511: no return
  put_u32(body, ultra_word(0, 7, 0));       // major 0: p1 is taken against the next major (200)
  put_u32(body, ultra_word(200, -512, 0));  // p1 = -512: no return
  for (int c = 4; c < 32; ++c) put_u32(body, ultra_word(300, 0, 0));
  const Bytes f = capsule(64 * 10, true, body);
  ASSERT_EQ(f.size(), 132u);
  Bytes next_body;
  put_u32(next_body, ultra_word(2000, 0, 0));
  for (int c = 1; c < 32; ++c) put_u32(next_body, ultra_word(0, 0, 0));
  const Bytes next = capsule(64 * 12, false, next_body);

  EXPECT_TRUE(capsule_valid(f.data(), f.size()));
  EXPECT_TRUE(capsule_start_flag(f.data()));
  EXPECT_DOUBLE_EQ(capsule_start_angle_deg(f.data()), 10.0);

  std::array<Sample, 96> out{};
  EXPECT_EQ(decode_capsule(FrameFormat::CapsuleUltra, f.data(), next.data(), 0.0, out), 0u);
  EXPECT_FLOAT_EQ(out[0].range_m, 1.488f);
  EXPECT_FLOAT_EQ(out[1].range_m, 1.494f);   // 1488 + 3 * 2
  EXPECT_FLOAT_EQ(out[2].range_m, 0.098f);   // next major 100 - 2 * 1
  EXPECT_FLOAT_EQ(out[3].range_m, 0.100f);
  EXPECT_EQ(out[4].range_m, 0.0f);
  EXPECT_EQ(out[4].quality, 0);
  EXPECT_FLOAT_EQ(out[5].range_m, 0.005f);   // next major 0 + 5
  EXPECT_EQ(out[6].range_m, 0.0f);           // major 0
  EXPECT_FLOAT_EQ(out[7].range_m, 0.207f);   // 200 + 7
  EXPECT_FLOAT_EQ(out[8].range_m, 0.200f);
  EXPECT_FLOAT_EQ(out[9].range_m, 0.200f);
  EXPECT_EQ(out[10].range_m, 0.0f);
  EXPECT_EQ(out[0].quality, kCapsuleQuality);
  // Last cabin's p2 = 0 against the next capsule's first major: code 2000 -> 4096 + 208 * 8 mm.
  EXPECT_FLOAT_EQ(out[95].range_m, 5.760f);
  // Angles spread from 10 to 12 degrees over 96 samples.
  EXPECT_FLOAT_EQ(out[0].angle_deg, 10.0f);
  EXPECT_NEAR(out[48].angle_deg, 11.0f, 1e-4);

  // Without the next capsule the last sample cannot be decoded.
  EXPECT_EQ(decode_capsule(FrameFormat::CapsuleUltra, f.data(), nullptr, 2.0, out), 1u);
  EXPECT_EQ(out[95].range_m, 0.0f);
  EXPECT_EQ(out[95].quality, 0);
  EXPECT_FLOAT_EQ(out[0].range_m, 1.488f);
}

TEST(UltraCapsule, CorruptByteFailsChecksum) {
  Bytes body(128, 0x11);
  Bytes f = capsule(0, false, body);
  EXPECT_TRUE(capsule_valid(f.data(), f.size()));
  f[40] ^= 0x04;
  EXPECT_FALSE(capsule_valid(f.data(), f.size()));
  f[40] ^= 0x04;
  f[0] = 0xB0 | (f[0] & 0x0F);  // wrong sync nibble
  EXPECT_FALSE(capsule_sync_ok(f.data()));
}

TEST(LegacyCapsule, HandEncodedCabinDecodes) {
  Bytes body;
  // Cabin 0: distance 1000 mm (<< 2 = 4000 = 0x0FA0) with compensation high bits 01;
  // second 2500 mm (10000 = 0x2710) with high bits 00; low nibbles 0x3 and 0x8.
  // Compensation 1: 0b01'0011 = 19 -> 19/8 deg; 2: 0b00'1000 = 8 -> 1 deg.
  body.insert(body.end(), {0xA1, 0x0F, 0x10, 0x27, 0x83});
  for (int c = 1; c < 16; ++c) body.insert(body.end(), {0x00, 0x00, 0x00, 0x00, 0x00});
  const Bytes f = capsule(64 * 100, false, body);
  const Bytes next = capsule(64 * 104, false, Bytes(80, 0));
  ASSERT_EQ(f.size(), 84u);
  std::array<Sample, 32> out{};
  EXPECT_EQ(decode_capsule(FrameFormat::CapsuleLegacy, f.data(), next.data(), 0.0, out), 0u);
  EXPECT_FLOAT_EQ(out[0].range_m, 1.0f);
  EXPECT_FLOAT_EQ(out[1].range_m, 2.5f);
  EXPECT_EQ(out[2].range_m, 0.0f);
  EXPECT_EQ(out[2].quality, 0);
  // 4 degrees over 32 samples = 0.125 per sample.
  EXPECT_NEAR(out[0].angle_deg, 100.0 - 19.0 / 8.0, 1e-4);
  EXPECT_NEAR(out[1].angle_deg, 100.125 - 1.0, 1e-4);
}

TEST(LegacyCapsule, NegativeCompensationIsSigned) {
  Bytes body{0xA3, 0x0F, 0x00, 0x00, 0x0F};  // 0b11'1111 = -1 -> +1/8 deg
  for (int c = 1; c < 16; ++c) body.insert(body.end(), {0, 0, 0, 0, 0});
  const Bytes f = capsule(64 * 50, false, body);
  std::array<Sample, 32> out{};
  decode_capsule(FrameFormat::CapsuleLegacy, f.data(), nullptr, 3.2, out);
  EXPECT_NEAR(out[0].angle_deg, 50.125, 1e-4);
}

TEST(DenseCapsule, DistancesInMillimetres) {
  Bytes body;
  for (int k = 0; k < 40; ++k) {
    const int mm = k == 7 ? 0 : 500 + 10 * k;
    body.push_back(static_cast<std::uint8_t>(mm & 0xFF));
    body.push_back(static_cast<std::uint8_t>(mm >> 8));
  }
  const Bytes f = capsule(64 * 359, false, body);
  const Bytes next = capsule(64 * 1, false, Bytes(80, 0));  // wraps through 360
  ASSERT_EQ(f.size(), 84u);
  std::array<Sample, 40> out{};
  decode_capsule(FrameFormat::CapsuleDense, f.data(), next.data(), 0.0, out);
  EXPECT_FLOAT_EQ(out[0].range_m, 0.5f);
  EXPECT_FLOAT_EQ(out[39].range_m, 0.89f);
  EXPECT_EQ(out[7].quality, 0);
  EXPECT_DOUBLE_EQ(capsule_span_deg(f.data(), next.data()), 2.0);
  EXPECT_NEAR(out[20].angle_deg, 0.0, 1e-4);  // 359 + 20 * 0.05
}

TEST(Capsules, EncoderRoundTripWithinTheCodeStep) {
  for (FrameFormat format : {FrameFormat::CapsuleLegacy, FrameFormat::CapsuleUltra, FrameFormat::CapsuleDense}) {
    const std::size_t n = samples_per_frame(format);
    // Two consecutive capsules of smoothly growing distances, a few no returns in predicted slots.
    std::vector<std::uint32_t> d(2 * n + 1);
    for (std::size_t k = 0; k < d.size(); ++k) {
      d[k] = (k % 11 == 5 && k % 3 != 0) ? 0 : static_cast<std::uint32_t>(300 + 97 * k);
    }
    const std::span<const std::uint32_t> all(d);
    const Bytes f = t::encode_capsule(format, 33.0, false, all.subspan(0, n), d[n]);
    const Bytes next = t::encode_capsule(format, 35.0, false, all.subspan(n, n), d[2 * n]);
    ASSERT_EQ(f.size(), frame_size(format)) << format_name(format);
    ASSERT_TRUE(capsule_valid(f.data(), f.size()));
    std::vector<Sample> out(n);
    decode_capsule(format, f.data(), next.data(), 0.0, out);
    for (std::size_t k = 0; k < n; ++k) {
      const double tol_mm =
          format == FrameFormat::CapsuleUltra ? (1 << decode_varbitscale(t::encode_varbitscale(d[k])).level) : 0.5;
      if (d[k] == 0) {
        EXPECT_EQ(out[k].quality, 0) << format_name(format) << " sample " << k;
        continue;
      }
      EXPECT_NEAR(static_cast<double>(out[k].range_m) * 1000.0, d[k], tol_mm + 1e-3)
          << format_name(format) << " sample " << k;
    }
  }
}

TEST(UltraCapsule, UnrepresentableJumpIsSentAsInvalidNotAsAWrongRange) {
  // A jump from 9 m to 0.3 m in a predicted slot exceeds the 10-bit prediction: no return.
  std::vector<std::uint32_t> d(96, 9000);
  d[1] = 300;
  const Bytes f = t::encode_capsule(FrameFormat::CapsuleUltra, 0.0, false, d, 9000);
  std::vector<Sample> out(96);
  decode_capsule(FrameFormat::CapsuleUltra, f.data(), f.data(), 0.0, out);
  EXPECT_EQ(out[1].quality, 0);
  EXPECT_NEAR(static_cast<double>(out[0].range_m), 9.0, 0.008);
  EXPECT_NEAR(static_cast<double>(out[2].range_m), 9.0, 0.008);
}
