#include "flydar/imu_gateway/messages.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

namespace flydar::mavlink {
namespace {

// Only these four are decoded; CRC_EXTRA and lengths from common.xml.
constexpr std::array<MessageInfo, 4> kMessages{{
    {kMsgHeartbeat, "HEARTBEAT", 50, 9, 9},
    {kMsgScaledImu, "SCALED_IMU", 170, 22, 24},
    {kMsgRawImu, "RAW_IMU", 144, 26, 29},
    {kMsgHighresImu, "HIGHRES_IMU", 93, 62, 63},
}};

// Little-endian field access.
class Reader {
 public:
  explicit Reader(const Frame& f) : p_(f.payload.data()) {}
  template <typename T>
  T get(std::size_t offset) const {
    static_assert(std::endian::native == std::endian::little, "MAVLink fields are little-endian");
    T v;
    std::memcpy(&v, p_ + offset, sizeof v);
    return v;
  }

 private:
  const std::uint8_t* p_;
};

class Writer {
 public:
  explicit Writer(std::size_t len) : buf_(len, 0) {}
  template <typename T>
  Writer& put(std::size_t offset, T v) {
    std::memcpy(buf_.data() + offset, &v, sizeof v);
    return *this;
  }
  std::vector<std::uint8_t> take() { return std::move(buf_); }

 private:
  std::vector<std::uint8_t> buf_;
};

}  // namespace

const MessageInfo* find_message(std::uint32_t msgid) {
  for (const auto& m : kMessages) {
    if (m.id == msgid) return &m;
  }
  return nullptr;
}

Heartbeat decode_heartbeat(const Frame& f) {
  const Reader r(f);
  Heartbeat m;
  m.custom_mode = r.get<std::uint32_t>(0);
  m.type = r.get<std::uint8_t>(4);
  m.autopilot = r.get<std::uint8_t>(5);
  m.base_mode = r.get<std::uint8_t>(6);
  m.system_status = r.get<std::uint8_t>(7);
  m.mavlink_version = r.get<std::uint8_t>(8);
  return m;
}

HighresImu decode_highres_imu(const Frame& f) {
  const Reader r(f);
  HighresImu m;
  m.time_usec = r.get<std::uint64_t>(0);
  float* fields[] = {&m.xacc,  &m.yacc,         &m.zacc,          &m.xgyro,        &m.ygyro,
                     &m.zgyro, &m.xmag,         &m.ymag,          &m.zmag,         &m.abs_pressure,
                     &m.diff_pressure, &m.pressure_alt, &m.temperature};
  for (std::size_t i = 0; i < std::size(fields); ++i) *fields[i] = r.get<float>(8 + 4 * i);
  m.fields_updated = r.get<std::uint16_t>(60);
  m.id = r.get<std::uint8_t>(62);
  return m;
}

ScaledImu decode_scaled_imu(const Frame& f) {
  const Reader r(f);
  ScaledImu m;
  m.time_boot_ms = r.get<std::uint32_t>(0);
  std::int16_t* fields[] = {&m.xacc, &m.yacc, &m.zacc, &m.xgyro, &m.ygyro, &m.zgyro, &m.xmag, &m.ymag, &m.zmag};
  for (std::size_t i = 0; i < std::size(fields); ++i) *fields[i] = r.get<std::int16_t>(4 + 2 * i);
  m.temperature = r.get<std::int16_t>(22);
  return m;
}

RawImu decode_raw_imu(const Frame& f) {
  const Reader r(f);
  RawImu m;
  m.time_usec = r.get<std::uint64_t>(0);
  std::int16_t* fields[] = {&m.xacc, &m.yacc, &m.zacc, &m.xgyro, &m.ygyro, &m.zgyro, &m.xmag, &m.ymag, &m.zmag};
  for (std::size_t i = 0; i < std::size(fields); ++i) *fields[i] = r.get<std::int16_t>(8 + 2 * i);
  m.id = r.get<std::uint8_t>(26);
  m.temperature = r.get<std::int16_t>(27);
  return m;
}

std::vector<std::uint8_t> encode_payload(const Heartbeat& m) {
  return Writer(9)
      .put(0, m.custom_mode)
      .put(4, m.type)
      .put(5, m.autopilot)
      .put(6, m.base_mode)
      .put(7, m.system_status)
      .put(8, m.mavlink_version)
      .take();
}

std::vector<std::uint8_t> encode_payload(const HighresImu& m) {
  Writer w(63);
  w.put(0, m.time_usec);
  const float fields[] = {m.xacc, m.yacc, m.zacc, m.xgyro, m.ygyro, m.zgyro, m.xmag,
                          m.ymag, m.zmag, m.abs_pressure, m.diff_pressure, m.pressure_alt, m.temperature};
  for (std::size_t i = 0; i < std::size(fields); ++i) w.put(8 + 4 * i, fields[i]);
  return w.put(60, m.fields_updated).put(62, m.id).take();
}

std::vector<std::uint8_t> encode_payload(const ScaledImu& m) {
  Writer w(24);
  w.put(0, m.time_boot_ms);
  const std::int16_t fields[] = {m.xacc, m.yacc, m.zacc, m.xgyro, m.ygyro, m.zgyro, m.xmag, m.ymag, m.zmag};
  for (std::size_t i = 0; i < std::size(fields); ++i) w.put(4 + 2 * i, fields[i]);
  return w.put(22, m.temperature).take();
}

std::vector<std::uint8_t> encode_payload(const RawImu& m) {
  Writer w(29);
  w.put(0, m.time_usec);
  const std::int16_t fields[] = {m.xacc, m.yacc, m.zacc, m.xgyro, m.ygyro, m.zgyro, m.xmag, m.ymag, m.zmag};
  for (std::size_t i = 0; i < std::size(fields); ++i) w.put(8 + 2 * i, fields[i]);
  return w.put(26, m.id).put(27, m.temperature).take();
}

namespace {
template <typename M>
constexpr std::uint32_t id_of() {
  if constexpr (std::is_same_v<M, Heartbeat>) return kMsgHeartbeat;
  if constexpr (std::is_same_v<M, HighresImu>) return kMsgHighresImu;
  if constexpr (std::is_same_v<M, ScaledImu>) return kMsgScaledImu;
  if constexpr (std::is_same_v<M, RawImu>) return kMsgRawImu;
}
}  // namespace

template <typename M>
std::vector<std::uint8_t> encode_message(const M& m, std::uint8_t seq, std::uint8_t sysid, std::uint8_t compid,
                                         const EncodeOptions& options) {
  const MessageInfo* info = find_message(id_of<M>());
  std::vector<std::uint8_t> payload = encode_payload(m);
  if (options.version == Version::V1) payload.resize(info->min_len);  // MAVLink 1 carries no extensions
  return encode_frame(info->id, info->crc_extra, payload, seq, sysid, compid, options);
}

template std::vector<std::uint8_t> encode_message(const Heartbeat&, std::uint8_t, std::uint8_t, std::uint8_t,
                                                  const EncodeOptions&);
template std::vector<std::uint8_t> encode_message(const HighresImu&, std::uint8_t, std::uint8_t, std::uint8_t,
                                                  const EncodeOptions&);
template std::vector<std::uint8_t> encode_message(const ScaledImu&, std::uint8_t, std::uint8_t, std::uint8_t,
                                                  const EncodeOptions&);
template std::vector<std::uint8_t> encode_message(const RawImu&, std::uint8_t, std::uint8_t, std::uint8_t,
                                                  const EncodeOptions&);

}  // namespace flydar::mavlink
