// The RPLIDAR device, checked by a decoder written here from the protocol description
// (request packets, response descriptors, 5-byte nodes, express and ultra capsules) rather than
// with the device's own code.
#include "flydar/sim/rplidar.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "flydar/sim/pacing.hpp"
#include "flydar/sim/recording.hpp"
#include "test_util.hpp"

namespace flydar::sim::rplidar {
namespace {

// ---- the independent decoder ----
std::vector<std::uint8_t> request(std::uint8_t cmd, std::vector<std::uint8_t> payload = {}) {
  std::vector<std::uint8_t> r{0xA5, cmd};
  if (cmd & 0x80) {
    r.push_back(static_cast<std::uint8_t>(payload.size()));
    r.insert(r.end(), payload.begin(), payload.end());
    std::uint8_t x = 0;
    for (auto b : r) x ^= b;
    r.push_back(x);
  }
  return r;
}

struct Descriptor {
  std::uint32_t size;
  int mode;
  std::uint8_t type;
};

class Reader {
 public:
  explicit Reader(std::vector<std::uint8_t> b) : b_(std::move(b)) {}
  bool more() const { return pos_ < b_.size(); }
  std::size_t left() const { return b_.size() - pos_; }
  std::uint8_t u8() { return b_.at(pos_++); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return u16() | (static_cast<std::uint32_t>(u16()) << 16); }
  std::vector<std::uint8_t> bytes(std::size_t n) {
    std::vector<std::uint8_t> v(b_.begin() + static_cast<long>(pos_), b_.begin() + static_cast<long>(pos_ + n));
    pos_ += n;
    return v;
  }
  Descriptor descriptor() {
    if (u8() != 0xA5 || u8() != 0x5A) throw std::runtime_error("descriptor sync bytes");
    const std::uint32_t v = u32();
    return {v & 0x3FFFFFFF, static_cast<int>(v >> 30), u8()};
  }

 private:
  std::vector<std::uint8_t> b_;
  std::size_t pos_ = 0;
};

// Distance code of the ultra cabins: 12-bit codes in five ranges of doubling step.
std::uint32_t vbs_decode(std::uint32_t code, int& level) {
  if (code >= 3328) return level = 4, 16384 + ((code - 3328) << 4);
  if (code >= 1792) return level = 3, 4096 + ((code - 1792) << 3);
  if (code >= 1280) return level = 2, 2048 + ((code - 1280) << 2);
  if (code >= 512) return level = 1, 512 + ((code - 512) << 1);
  return level = 0, code;
}

bool capsule_checksum_ok(const std::vector<std::uint8_t>& c) {
  std::uint8_t x = 0;
  for (std::size_t i = 2; i < c.size(); ++i) x ^= c[i];
  return (c[0] >> 4) == 0xA && (c[1] >> 4) == 0x5 && (c[0] & 0xF) == (x & 0xF) && (c[1] & 0xF) == (x >> 4);
}

// Ultra capsule -> 96 distances (mm); needs the next capsule's first major code.
std::vector<std::uint32_t> decode_ultra(const std::vector<std::uint8_t>& c, std::uint32_t next_major_code) {
  auto word = [&](std::size_t cabin) {
    std::uint32_t w = 0;
    for (int b = 3; b >= 0; --b) w = (w << 8) | c[4 + cabin * 4 + static_cast<std::size_t>(b)];
    return w;
  };
  auto signed10 = [](std::uint32_t v) { return (v & 0x200) ? static_cast<int>(v) - 1024 : static_cast<int>(v); };
  std::vector<std::uint32_t> d;
  for (std::size_t cabin = 0; cabin < 32; ++cabin) {
    const std::uint32_t w = word(cabin);
    const std::uint32_t major2_code = cabin + 1 < 32 ? (word(cabin + 1) & 0xFFF) : next_major_code;
    int l1 = 0, l2 = 0;
    const std::uint32_t major = vbs_decode(w & 0xFFF, l1);
    const std::uint32_t major2 = vbs_decode(major2_code, l2);
    std::uint32_t base1 = major;
    if (major == 0 && major2 != 0) base1 = major2, l1 = l2;
    const int p1 = signed10((w >> 12) & 0x3FF), p2 = signed10(w >> 22);
    d.push_back(major);
    d.push_back((p1 == 511 || p1 == -512) ? 0 : static_cast<std::uint32_t>(static_cast<int>(base1) + p1 * (1 << l1)));
    d.push_back((p2 == 511 || p2 == -512) ? 0 : static_cast<std::uint32_t>(static_cast<int>(major2) + p2 * (1 << l2)));
  }
  return d;
}

std::vector<std::uint8_t> drain(Device& dev) {
  std::vector<std::uint8_t> out;
  for (auto& c : dev.take_output()) out.insert(out.end(), c.bytes.begin(), c.bytes.end());
  return out;
}

// Synthetic laser samples at 16 kHz: a smooth wall 1..9 m away, every 50th a no-return.
std::vector<LaserSample> samples(std::size_t n, std::int64_t t0 = 1'000'000'000) {
  std::vector<LaserSample> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    v[i].index = i;
    v[i].t_ns = t0 + static_cast<std::int64_t>(i) * 62500;
    const double r = 5.0 + 4.0 * std::sin(static_cast<double>(i) / 700.0);
    v[i].range_m = static_cast<float>(r);
    v[i].quality = i % 50 == 7 ? 0 : 200;
    if (v[i].quality == 0) v[i].range_m = 0;
    v[i].beam_heading_rad = std::fmod(static_cast<double>(i) * 0.002, 2 * M_PI);
  }
  return v;
}

// ---- tests ----
TEST(Rplidar, VariableBitScaleRoundTrip) {
  for (std::uint32_t d = 0; d < 28600; d += 3) {
    std::uint32_t level = 0;
    int dl = 0;
    const std::uint32_t back = vbs_decode(varbitscale_encode(d, level), dl);
    EXPECT_EQ(static_cast<int>(level), dl);
    ASSERT_LE(std::abs(static_cast<int>(back) - static_cast<int>(d)), (1 << dl) / 2 + (dl ? 1 : 0)) << d;
  }
}

TEST(Rplidar, InfoHealthSampleRateAndConf) {
  Device dev(DeviceConfig{}, 16000);
  std::vector<std::uint8_t> in{0x00, 0x13};  // garbage first
  for (auto cmd : {cmd::kGetInfo, cmd::kGetHealth, cmd::kGetSampleRate}) {
    const auto r = request(cmd);
    in.insert(in.end(), r.begin(), r.end());
  }
  dev.receive(in, 0);
  Reader r(drain(dev));
  Descriptor d = r.descriptor();
  EXPECT_EQ(d.size, 20u);
  EXPECT_EQ(d.mode, 0);
  EXPECT_EQ(d.type, 0x04);
  EXPECT_EQ(r.u8() >> 4, 3);  // model: A3 series
  const std::uint16_t fw = r.u16();
  EXPECT_EQ(fw >> 8, 1);
  EXPECT_EQ(fw & 0xFF, 29);
  r.bytes(17);
  d = r.descriptor();
  EXPECT_EQ(d.type, 0x06);
  EXPECT_EQ(r.u8(), 0);   // status OK
  EXPECT_EQ(r.u16(), 0);  // error code
  d = r.descriptor();
  EXPECT_EQ(d.type, 0x15);
  EXPECT_EQ(r.u16(), 250);
  EXPECT_EQ(r.u16(), 125);
  EXPECT_FALSE(r.more());
  EXPECT_EQ(dev.stats().ignored_bytes, 2u);

  // GET_LIDAR_CONF: mode count, then the name and samples duration of mode 3.
  auto conf = [&](std::uint32_t type, std::vector<std::uint8_t> extra = {}) {
    std::vector<std::uint8_t> p{static_cast<std::uint8_t>(type), static_cast<std::uint8_t>(type >> 8), 0, 0};
    p.insert(p.end(), extra.begin(), extra.end());
    dev.receive(request(cmd::kGetLidarConf, p), 0);
    Reader rr(drain(dev));
    const Descriptor dd = rr.descriptor();
    EXPECT_EQ(dd.type, 0x20);
    EXPECT_EQ(rr.u32(), type);
    return rr.bytes(dd.size - 4);
  };
  EXPECT_EQ(conf(0x70), (std::vector<std::uint8_t>{4, 0}));
  const auto name = conf(0x7F, {3, 0});
  EXPECT_EQ(std::string(name.begin(), name.end() - 1), "Sensitivity");
  const auto us = conf(0x71, {3, 0});
  EXPECT_EQ(us[0] | (us[1] << 8) | (us[2] << 16), 16000);  // 62.5 us in q8
  EXPECT_EQ(conf(0x75, {3, 0}), (std::vector<std::uint8_t>{0x84}));
  EXPECT_EQ(conf(0x7C), (std::vector<std::uint8_t>{3, 0}));
}

TEST(Rplidar, BadRequestsAreCountedNotAnswered) {
  Device dev(DeviceConfig{}, 16000);
  auto r = request(cmd::kExpressScan, {3, 0, 0, 0, 0});
  r.back() ^= 0xFF;  // corrupt checksum
  dev.receive(r, 0);
  dev.receive(request(cmd::kExpressScan, {9, 0, 0, 0, 0}), 0);  // unknown mode
  dev.receive(request(0x77), 0);                                // unknown command
  EXPECT_TRUE(drain(dev).empty());
  EXPECT_EQ(dev.stats().bad_requests, 3u);
  EXPECT_FALSE(dev.scanning());
  // A request split over two reads, the second part arriving in time, still works.
  const auto info = request(cmd::kGetHealth);
  dev.receive(std::span<const std::uint8_t>(info).subspan(0, 1), 0);
  dev.receive(std::span<const std::uint8_t>(info).subspan(1), 1'000'000);
  EXPECT_EQ(drain(dev).size(), 10u);
}

TEST(Rplidar, StandardScanNodes) {
  Device dev(DeviceConfig{}, 16000);
  dev.receive(request(cmd::kScan), 0);
  const auto in = samples(4000);
  for (const auto& s : in) dev.on_sample(s);
  Reader r(drain(dev));
  const Descriptor d = r.descriptor();
  EXPECT_EQ(d.size, 5u);
  EXPECT_EQ(d.mode, 1);
  EXPECT_EQ(d.type, 0x81);
  std::size_t k = 0;
  while (r.more()) {
    const auto n = r.bytes(5);
    const bool s = n[0] & 1, not_s = (n[0] >> 1) & 1;
    ASSERT_NE(s, not_s);
    ASSERT_EQ(n[1] & 1, 1);  // check bit
    EXPECT_EQ(s, k == 0);
    const LaserSample& src = in[k * 4];  // 4 kHz: every 4th laser sample
    const double dist_mm = (n[3] | (n[4] << 8)) / 4.0;
    EXPECT_NEAR(dist_mm, src.quality ? static_cast<double>(src.range_m) * 1000.0 : 0.0, 0.13);
    EXPECT_EQ(n[0] >> 2, src.quality >> 2);
    EXPECT_EQ(((n[1] | (n[2] << 8)) >> 1), 0);  // the laser does not rotate relative to the body
    ++k;
  }
  EXPECT_EQ(k, 1000u);
}

TEST(Rplidar, LegacyExpressCapsules) {
  Device dev(DeviceConfig{}, 16000);
  dev.receive(request(cmd::kExpressScan, {0, 0, 0, 0, 0}), 0);
  const auto in = samples(6400);
  for (const auto& s : in) dev.on_sample(s);
  Reader r(drain(dev));
  const Descriptor d = r.descriptor();
  EXPECT_EQ(d.size, 84u);
  EXPECT_EQ(d.type, 0x82);
  std::size_t k = 0, capsules = 0;
  while (r.left() >= 84) {
    const auto c = r.bytes(84);
    ASSERT_TRUE(capsule_checksum_ok(c));
    EXPECT_EQ((c[3] >> 7) != 0, capsules == 0);  // new-scan flag on the first capsule only
    for (std::size_t i = 0; i < 32; ++i) {
      const std::size_t o = 4 + (i / 2) * 5 + (i % 2) * 2;
      const std::uint32_t mm = (c[o] | (c[o + 1] << 8)) >> 2;
      const LaserSample& src = in[k * 2];  // 8 kHz: every 2nd sample
      EXPECT_NEAR(mm, src.quality ? static_cast<double>(src.range_m) * 1000.0 : 0.0, 0.51);
      ++k;
    }
    ++capsules;
  }
  EXPECT_EQ(capsules, 100u);
}

TEST(Rplidar, UltraCapsulesCarryEverySample) {
  Device dev(DeviceConfig{}, 16000);
  dev.receive(request(cmd::kExpressScan, {3, 0, 0, 0, 0}), 0);
  std::vector<LaserSample> in = samples(96 * 40 + 1);
  in[500].range_m = 30.0f;  // beyond the encoding: sent as a no-return and counted
  for (const auto& s : in) dev.on_sample(s);
  Reader r(drain(dev));
  const Descriptor d = r.descriptor();
  EXPECT_EQ(d.size, 132u);
  EXPECT_EQ(d.mode, 1);
  EXPECT_EQ(d.type, 0x84);
  std::vector<std::vector<std::uint8_t>> caps;
  while (r.left() >= 132) caps.push_back(r.bytes(132));
  ASSERT_EQ(caps.size(), 40u);  // the 41st waits for the next capsule's first sample
  std::size_t k = 0;
  for (std::size_t c = 0; c < caps.size(); ++c) {
    ASSERT_TRUE(capsule_checksum_ok(caps[c]));
    EXPECT_EQ((caps[c][3] >> 7) != 0, c == 0);
    std::uint32_t unused_level = 0;
    const std::uint32_t next =
        c + 1 < caps.size() ? ((caps[c + 1][4] | (caps[c + 1][5] << 8)) & 0xFFF)
                            : varbitscale_encode(static_cast<std::uint32_t>(std::lround(in[96 * 40].range_m * 1000)), unused_level);
    for (std::uint32_t mm : decode_ultra(caps[c], next)) {
      const LaserSample& src = in[k];
      double want = (src.quality && src.range_m < 26.0f) ? static_cast<double>(src.range_m) * 1000.0 : 0.0;
      // A cabin's third sample is coded relative to the next cabin's first: when that one has no
      // return, a distance above 510 mm cannot be carried (the format's limit, counted as a loss).
      if (k % 3 == 2 && in[k + 1].quality == 0) want = 0.0;
      if (want == 0) {
        EXPECT_EQ(mm, 0u) << k;
      } else {
        EXPECT_NEAR(mm, want, want > 4096 ? 4.6 : 2.6) << k;  // half the code's step, plus rounding
      }
      ++k;
    }
  }
  EXPECT_EQ(k, 96u * 40);
  EXPECT_EQ(dev.stats().encoding_losses, 1u + 26u);  // the 30 m sample and the 26 cabins above
}

TEST(Rplidar, UltraStreamFromTheSimulator) {
  SimConfig c = make_scenario("survey");
  c.duration_s = 9.0;
  Device dev(DeviceConfig{}, c.laser.rate_hz);
  dev.receive(request(cmd::kExpressScan, {2, 0, 0, 0, 0}), c.start_ns);
  const Recording rec = simulate(c, testing::lab(), true);
  BytePacer line(256000);
  std::size_t max_backlog = 0;
  for (const auto& s : rec.laser) {
    dev.on_sample(s);
    for (auto& chunk : dev.take_output()) line.push(chunk.t_ns, chunk.bytes);
    std::vector<std::uint8_t> sink;
    line.pop_due(s.t_ns, sink);
    max_backlog = std::max(max_backlog, line.queued());
  }
  // 16 kHz in ultra capsules (22,000 bytes/s) fits a 256000-baud line (25,600 bytes/s).
  EXPECT_LT(max_backlog, 300u);
  EXPECT_EQ(line.dropped(), 0u);
  EXPECT_GT(dev.stats().samples_sent, rec.laser.size() - 200);
}

TEST(Rplidar, StopResetAndBanner) {
  DeviceConfig cfg;
  cfg.reset_time_s = 0.5;
  Device dev(cfg, 16000);
  dev.receive(request(cmd::kScan), 0);
  EXPECT_TRUE(dev.scanning());
  dev.receive(request(cmd::kStop), 1'000'000);
  EXPECT_FALSE(dev.scanning());
  drain(dev);
  for (const auto& s : samples(100)) dev.on_sample(s);
  EXPECT_TRUE(drain(dev).empty());

  dev.receive(request(cmd::kReset), 2'000'000'000);
  dev.receive(request(cmd::kGetHealth), 2'100'000'000);  // ignored while rebooting
  dev.advance(2'600'000'000);
  const auto out = drain(dev);
  const std::string text(out.begin(), out.end());
  EXPECT_EQ(text.rfind("RP LIDAR System.", 0), 0u) << text;
  EXPECT_EQ(dev.stats().ignored_bytes, 2u);
  dev.receive(request(cmd::kGetHealth), 2'700'000'000);
  EXPECT_EQ(drain(dev).size(), 10u);
}

}  // namespace
}  // namespace flydar::sim::rplidar
