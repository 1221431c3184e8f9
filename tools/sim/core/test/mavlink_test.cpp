// The MAVLink stream, checked by a decoder written here from the MAVLink specification
// (mavlink.io serialization, common.xml field lists) rather than with the generator's code:
// its own bitwise CRC, CRC_EXTRA derived from the message definitions as mavgen does, framing,
// sequence numbers, payload truncation and field values.
#include "flydar/sim/mavlink.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "flydar/sim/recording.hpp"
#include "test_util.hpp"

namespace flydar::sim {
namespace {

// ---- the independent decoder ----
std::uint16_t crc16_mcrf4xx(const std::vector<std::uint8_t>& bytes, std::uint16_t crc = 0xFFFF) {
  for (std::uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = (crc & 1) ? static_cast<std::uint16_t>((crc >> 1) ^ 0x8408) : static_cast<std::uint16_t>(crc >> 1);
  }
  return crc;
}

struct Field {
  std::string type, name;
  bool extension = false;
};
struct Definition {
  std::string name;
  std::uint32_t id;
  std::vector<Field> fields;  // as listed in common.xml
};

int type_size(const std::string& t) {
  if (t == "uint64_t" || t == "int64_t" || t == "double") return 8;
  if (t == "uint32_t" || t == "int32_t" || t == "float") return 4;
  if (t == "uint16_t" || t == "int16_t") return 2;
  return 1;
}

// Wire order: base fields sorted by size (stable, largest first), then extensions as listed.
std::vector<Field> wire_order(const Definition& d) {
  std::vector<Field> base, ext;
  for (const auto& f : d.fields) (f.extension ? ext : base).push_back(f);
  std::stable_sort(base.begin(), base.end(), [](const Field& a, const Field& b) { return type_size(a.type) > type_size(b.type); });
  base.insert(base.end(), ext.begin(), ext.end());
  return base;
}

std::uint8_t crc_extra(const Definition& d) {
  auto text = [](const std::string& s) { return std::vector<std::uint8_t>(s.begin(), s.end()); };
  std::uint16_t crc = crc16_mcrf4xx(text(d.name + " "));
  for (const auto& f : wire_order(d)) {
    if (f.extension) continue;
    crc = crc16_mcrf4xx(text(f.type + " "), crc);
    crc = crc16_mcrf4xx(text(f.name + " "), crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

std::vector<Field> fields(const std::string& type, std::initializer_list<const char*> names) {
  std::vector<Field> out;
  for (const char* n : names) out.push_back({type, n});
  return out;
}

std::map<std::uint32_t, Definition> common_xml() {
  std::map<std::uint32_t, Definition> defs;
  Definition hb{"HEARTBEAT", 0, {}};
  hb.fields = {{"uint8_t", "type"}, {"uint8_t", "autopilot"}, {"uint8_t", "base_mode"}, {"uint32_t", "custom_mode"},
               {"uint8_t", "system_status"}, {"uint8_t", "mavlink_version"}};
  Definition hr{"HIGHRES_IMU", 105, {{"uint64_t", "time_usec"}}};
  for (auto& f : fields("float", {"xacc", "yacc", "zacc", "xgyro", "ygyro", "zgyro", "xmag", "ymag", "zmag",
                                  "abs_pressure", "diff_pressure", "pressure_alt", "temperature"})) {
    hr.fields.push_back(f);
  }
  hr.fields.push_back({"uint16_t", "fields_updated"});
  hr.fields.push_back({"uint8_t", "id", true});
  Definition si{"SCALED_IMU", 26, {{"uint32_t", "time_boot_ms"}}};
  for (auto& f : fields("int16_t", {"xacc", "yacc", "zacc", "xgyro", "ygyro", "zgyro", "xmag", "ymag", "zmag"})) si.fields.push_back(f);
  si.fields.push_back({"int16_t", "temperature", true});
  Definition ri{"RAW_IMU", 27, {{"uint64_t", "time_usec"}}};
  for (auto& f : fields("int16_t", {"xacc", "yacc", "zacc", "xgyro", "ygyro", "zgyro", "xmag", "ymag", "zmag"})) ri.fields.push_back(f);
  ri.fields.push_back({"uint8_t", "id", true});
  ri.fields.push_back({"int16_t", "temperature", true});
  for (auto* d : {&hb, &hr, &si, &ri}) defs[d->id] = *d;
  return defs;
}

int payload_length(const Definition& d, bool with_extensions) {
  int n = 0;
  for (const auto& f : d.fields) n += (!f.extension || with_extensions) ? type_size(f.type) : 0;
  return n;
}

struct Frame {
  int version;
  std::uint8_t len, seq, sysid, compid;
  std::uint32_t msgid;
  std::vector<std::uint8_t> payload;  // zero-filled to the full length
};

// Decodes a byte stream into frames; throws on anything malformed.
std::vector<Frame> decode(const std::vector<std::uint8_t>& s) {
  static const auto defs = common_xml();
  std::vector<Frame> out;
  std::size_t i = 0;
  while (i < s.size()) {
    Frame f{};
    const std::uint8_t magic = s.at(i);
    if (magic != 0xFD && magic != 0xFE) throw std::runtime_error("bad magic at " + std::to_string(i));
    f.version = magic == 0xFD ? 2 : 1;
    const std::size_t header = f.version == 2 ? 10 : 6;
    f.len = s.at(i + 1);
    if (f.version == 2) {
      if (s.at(i + 2) != 0 || s.at(i + 3) != 0) throw std::runtime_error("unexpected incompat/compat flags");
      f.seq = s.at(i + 4), f.sysid = s.at(i + 5), f.compid = s.at(i + 6);
      f.msgid = s.at(i + 7) | (s.at(i + 8) << 8) | (static_cast<std::uint32_t>(s.at(i + 9)) << 16);
    } else {
      f.seq = s.at(i + 2), f.sysid = s.at(i + 3), f.compid = s.at(i + 4), f.msgid = s.at(i + 5);
    }
    const Definition& d = defs.at(f.msgid);
    std::vector<std::uint8_t> crc_input(s.begin() + static_cast<long>(i) + 1, s.begin() + static_cast<long>(i + header + f.len));
    crc_input.push_back(crc_extra(d));
    const std::uint16_t crc = crc16_mcrf4xx(crc_input);
    const auto got = static_cast<std::uint16_t>(s.at(i + header + f.len) | (s.at(i + header + f.len + 1) << 8));
    if (crc != got) throw std::runtime_error("CRC mismatch in message " + std::to_string(f.msgid));
    f.payload.assign(s.begin() + static_cast<long>(i + header), s.begin() + static_cast<long>(i + header + f.len));
    f.payload.resize(static_cast<std::size_t>(payload_length(d, true)), 0);
    out.push_back(f);
    i += header + f.len + 2;
  }
  return out;
}

template <typename T>
T get(const Frame& f, std::size_t offset) {
  T v;
  std::memcpy(&v, f.payload.data() + offset, sizeof v);  // the wire is little-endian, as this host
  return v;
}

// ---- tests ----
TEST(Mavlink, CrcExtraFromTheDefinitionsMatchesTheGenerator) {
  const auto defs = common_xml();
  EXPECT_EQ(crc_extra(defs.at(0)), 50);
  EXPECT_EQ(crc_extra(defs.at(105)), 93);
  EXPECT_EQ(crc_extra(defs.at(26)), 170);
  EXPECT_EQ(crc_extra(defs.at(27)), 144);
  EXPECT_EQ(mavlink::kHeartbeat.crc_extra, 50);
  EXPECT_EQ(mavlink::kHighresImu.crc_extra, 93);
  EXPECT_EQ(mavlink::kScaledImu.crc_extra, 170);
  EXPECT_EQ(mavlink::kRawImu.crc_extra, 144);
  EXPECT_EQ(payload_length(defs.at(105), false), mavlink::kHighresImu.base_length);
  EXPECT_EQ(payload_length(defs.at(105), true), mavlink::kHighresImu.length);
  EXPECT_EQ(payload_length(defs.at(26), true), mavlink::kScaledImu.length);
  EXPECT_EQ(payload_length(defs.at(27), true), mavlink::kRawImu.length);
  EXPECT_EQ(payload_length(defs.at(0), true), mavlink::kHeartbeat.length);
}

struct Stream {
  std::vector<std::uint8_t> bytes;
  std::vector<ImuMeasurement> imu;
};

Stream generate(int version, double seconds) {
  SimConfig c = make_scenario("hover");
  c.duration_s = seconds;
  c.laser.enabled = false;
  mavlink::MavlinkConfig mc;
  mc.version = version;
  mc.scaled_imu_hz = 50;
  mc.raw_imu_hz = 25;
  mavlink::Streamer streamer(mc, c);
  const Recording rec = simulate(c, testing::lab(), false);
  Stream s;
  for (const auto& m : rec.imu) {
    for (const auto& p : streamer.on_imu(m, true)) s.bytes.insert(s.bytes.end(), p.bytes.begin(), p.bytes.end());
  }
  s.imu = rec.imu;
  return s;
}

TEST(Mavlink, V2StreamDecodesWithFieldsAndSequence) {
  const Stream s = generate(2, 3.0);
  const auto frames = decode(s.bytes);
  std::map<std::uint32_t, int> count;
  std::size_t imu_index = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    EXPECT_EQ(f.version, 2);
    EXPECT_EQ(f.sysid, 1);
    EXPECT_EQ(f.compid, 1);
    EXPECT_EQ(f.seq, static_cast<std::uint8_t>(k));  // one counter for the link, wrapping at 256
    ++count[f.msgid];
    if (f.msgid == 105) {
      const ImuMeasurement& m = s.imu.at(imu_index++);
      EXPECT_EQ(get<std::uint64_t>(f, 0), m.time_usec);
      EXPECT_EQ(get<float>(f, 8), static_cast<float>(m.accel_m_s2.x()));
      EXPECT_EQ(get<float>(f, 28), static_cast<float>(m.gyro_rad_s.z()));
      EXPECT_EQ(get<float>(f, 32), static_cast<float>(m.mag_gauss.x()));
      EXPECT_EQ(get<float>(f, 40), static_cast<float>(m.mag_gauss.z()));
      EXPECT_EQ(get<float>(f, 56), m.temperature_c);
      EXPECT_EQ(get<std::uint16_t>(f, 60), m.fields_updated);
      EXPECT_EQ(f.payload[62], 0);  // id
    }
    if (f.msgid == 0) {
      EXPECT_EQ(f.payload[5], 12);  // MAV_AUTOPILOT_PX4
      EXPECT_EQ(f.payload[8], 3);   // mavlink_version
    }
    if (f.msgid == 26) {
      const ImuMeasurement& m = s.imu.at(imu_index - 1);
      EXPECT_EQ(get<std::uint32_t>(f, 0), m.time_usec / 1000);
      EXPECT_EQ(get<std::int16_t>(f, 14), std::clamp(std::lround(m.gyro_rad_s.z() * 1000), -32768L, 32767L));
    }
  }
  EXPECT_EQ(count[105], 600);  // every IMU measurement at 200 Hz
  EXPECT_EQ(count[0], 3);      // 1 Hz
  EXPECT_EQ(count[26], 150);   // 50 Hz
  EXPECT_EQ(count[27], 75);    // 25 Hz
  EXPECT_GT(frames.size(), 256u);
}

TEST(Mavlink, V1StreamCarriesNoExtensions) {
  const Stream s = generate(1, 1.0);
  const auto frames = decode(s.bytes);
  ASSERT_FALSE(frames.empty());
  for (const auto& f : frames) {
    EXPECT_EQ(f.version, 1);
    if (f.msgid == 105) {
      EXPECT_EQ(f.len, 62);
    }
    if (f.msgid == 27) {
      EXPECT_EQ(f.len, 26);
    }
  }
}

TEST(Mavlink, V2TruncatesTrailingZeros) {
  mavlink::Framer framer(2, 1, 1);
  ImuMeasurement m;
  m.time_usec = 5;  // every other field zero
  auto bytes = framer.frame(mavlink::kHighresImu, mavlink::pack_highres_imu(m));
  auto frames = decode(bytes);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].len, 1);
  EXPECT_EQ(get<std::uint64_t>(frames[0], 0), 5u);
  m.fields_updated = 0x1C0;
  bytes = framer.frame(mavlink::kHighresImu, mavlink::pack_highres_imu(m));
  frames = decode(bytes);
  EXPECT_EQ(frames[0].len, 62);
  EXPECT_EQ(frames[0].seq, 1);
  EXPECT_EQ(get<std::uint16_t>(frames[0], 60), 0x1C0);
}

TEST(Mavlink, DecimatedStreamKeepsFreshBits) {
  SimConfig c = make_scenario("hover");
  c.duration_s = 2.0;
  mavlink::MavlinkConfig mc;
  mc.highres_imu_hz = 50;  // PX4's default onboard rate, below the 200 Hz measurements
  mavlink::Streamer streamer(mc, c);
  const Recording rec = simulate(c, testing::lab(), false);
  std::vector<std::uint8_t> bytes;
  for (const auto& m : rec.imu) {
    for (const auto& p : streamer.on_imu(m, true)) bytes.insert(bytes.end(), p.bytes.begin(), p.bytes.end());
  }
  int highres = 0, with_mag = 0;
  for (const auto& f : decode(bytes)) {
    if (f.msgid != 105) continue;
    ++highres;
    with_mag += (get<std::uint16_t>(f, 60) & 0x1C0) == 0x1C0;
  }
  EXPECT_EQ(highres, 100);
  EXPECT_GE(with_mag, 98);  // a 100 Hz magnetometer is new in (almost) every 50 Hz message
}

TEST(Mavlink, TlogRecordsHaveBigEndianMicroseconds) {
  std::vector<std::uint8_t> out;
  const std::vector<std::uint8_t> pkt{0xFD, 1, 2};
  mavlink::append_tlog_record(out, 1'704'067'200'123'456'789LL, pkt);
  ASSERT_EQ(out.size(), 11u);
  std::uint64_t us = 0;
  for (int i = 0; i < 8; ++i) us = (us << 8) | out[static_cast<std::size_t>(i)];
  EXPECT_EQ(us, 1'704'067'200'123'456ull);
  EXPECT_EQ(out[8], 0xFD);
}

}  // namespace
}  // namespace flydar::sim
