#include "flydar/sim/mavlink.hpp"

#include <algorithm>
#include <cmath>

#include "bytes.hpp"
#include "flydar/common/frames.hpp"

namespace flydar::sim::mavlink {
namespace {

std::int16_t clamp16(double v) {
  if (!std::isfinite(v)) return 0;
  return static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L));
}

constexpr double kGravity = 9.80665;

}  // namespace

std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ (tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

std::uint16_t crc_calculate(std::span<const std::uint8_t> bytes) {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t b : bytes) crc = crc_accumulate(b, crc);
  return crc;
}

void load_mavlink_config(ConfigMap& m, MavlinkConfig& c) {
  m.get("version", c.version, 1, 2);
  int sys = c.system_id, comp = c.component_id, type = c.mav_type;
  m.get("system_id", sys, 1, 255);
  m.get("component_id", comp, 0, 255);
  m.get("mav_type", type, 0, 255);
  c.system_id = static_cast<std::uint8_t>(sys);
  c.component_id = static_cast<std::uint8_t>(comp);
  c.mav_type = static_cast<std::uint8_t>(type);
  m.get("heartbeat_hz", c.heartbeat_hz, 0.0, 1000.0);
  m.get("highres_imu_hz", c.highres_imu_hz, 0.0, 10000.0);
  m.get("scaled_imu_hz", c.scaled_imu_hz, 0.0, 10000.0);
  m.get("raw_imu_hz", c.raw_imu_hz, 0.0, 10000.0);
}

std::vector<std::uint8_t> pack_heartbeat(std::uint8_t mav_type, bool armed, bool active) {
  std::vector<std::uint8_t> p;
  LeWriter w(p);
  w.u32(1u << 16);       // custom_mode: PX4 main mode MANUAL
  w.u8(mav_type);        // type
  w.u8(12);              // autopilot: MAV_AUTOPILOT_PX4
  // base_mode: CUSTOM_MODE_ENABLED | MANUAL_INPUT_ENABLED (| SAFETY_ARMED)
  w.u8(static_cast<std::uint8_t>(1 | 64 | (armed ? 128 : 0)));
  w.u8(active ? 4 : 3);  // system_status: MAV_STATE_ACTIVE or MAV_STATE_STANDBY
  w.u8(3);               // mavlink_version
  return p;
}

std::vector<std::uint8_t> pack_highres_imu(const ImuMeasurement& m) {
  std::vector<std::uint8_t> p;
  p.reserve(kHighresImu.length);
  LeWriter w(p);
  w.u64(m.time_usec);
  for (int k = 0; k < 3; ++k) w.f32(static_cast<float>(m.accel_m_s2[k]));
  for (int k = 0; k < 3; ++k) w.f32(static_cast<float>(m.gyro_rad_s[k]));
  for (int k = 0; k < 3; ++k) w.f32(static_cast<float>(m.mag_gauss[k]));
  w.f32(m.abs_pressure_hpa);
  w.f32(0.0f);  // diff_pressure: no airspeed sensor
  w.f32(m.pressure_alt_m);
  w.f32(m.temperature_c);
  w.u16(m.fields_updated);
  w.u8(0);  // id (extension): IMU 0
  return p;
}

std::vector<std::uint8_t> pack_scaled_imu(const ImuMeasurement& m) {
  std::vector<std::uint8_t> p;
  LeWriter w(p);
  w.u32(static_cast<std::uint32_t>(m.time_usec / 1000));  // time_boot_ms
  for (int k = 0; k < 3; ++k) w.i16(clamp16(m.accel_m_s2[k] / kGravity * 1000.0));  // mG
  for (int k = 0; k < 3; ++k) w.i16(clamp16(m.gyro_rad_s[k] * 1000.0));             // mrad/s
  for (int k = 0; k < 3; ++k) w.i16(clamp16(m.mag_gauss[k] * 1000.0));              // mgauss
  w.i16(clamp16(static_cast<double>(m.temperature_c) * 100.0));  // temperature (extension), cdegC
  return p;
}

std::vector<std::uint8_t> pack_raw_imu(const ImuMeasurement& m, const SimConfig& s) {
  std::vector<std::uint8_t> p;
  LeWriter w(p);
  w.u64(m.time_usec);
  const double accel_lsb = s.accel.lsb_g * kGravity;
  const double gyro_lsb = deg_to_rad(s.gyro.lsb_dps);
  for (int k = 0; k < 3; ++k) w.i16(clamp16(m.accel_m_s2[k] / accel_lsb));
  for (int k = 0; k < 3; ++k) w.i16(clamp16(m.gyro_rad_s[k] / gyro_lsb));
  for (int k = 0; k < 3; ++k) w.i16(clamp16(s.mag.lsb_gauss > 0 ? m.mag_gauss[k] / s.mag.lsb_gauss : 0.0));
  w.u8(0);                                   // id (extension)
  w.i16(clamp16(static_cast<double>(m.temperature_c) * 100.0));   // temperature (extension), cdegC
  return p;
}

Framer::Framer(int version, std::uint8_t system_id, std::uint8_t component_id)
    : version_(version), system_id_(system_id), component_id_(component_id) {}

std::vector<std::uint8_t> Framer::frame(const MessageSpec& spec, std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> f;
  std::size_t len = std::min<std::size_t>(payload.size(), version_ == 1 ? spec.base_length : spec.length);
  if (version_ == 2) {
    while (len > 1 && payload[len - 1] == 0) --len;  // MAVLink 2 payload truncation
    f = {0xFD, static_cast<std::uint8_t>(len), 0, 0, seq_, system_id_, component_id_,
         static_cast<std::uint8_t>(spec.id), static_cast<std::uint8_t>(spec.id >> 8),
         static_cast<std::uint8_t>(spec.id >> 16)};
  } else {
    f = {0xFE, static_cast<std::uint8_t>(len), seq_, system_id_, component_id_, static_cast<std::uint8_t>(spec.id)};
  }
  f.insert(f.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(len));
  std::uint16_t crc = crc_calculate(std::span<const std::uint8_t>(f).subspan(1));
  crc = crc_accumulate(spec.crc_extra, crc);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  ++seq_;
  return f;
}

Streamer::Streamer(const MavlinkConfig& config, const SimConfig& sim)
    : config_(config), sim_(sim), framer_(config.version, config.system_id, config.component_id) {}

bool Streamer::due(double hz, std::int64_t& next_ns, std::int64_t t_ns) const {
  if (hz <= 0) return false;
  if (t_ns < next_ns) return false;
  const auto period = static_cast<std::int64_t>(std::llround(1e9 / hz));
  next_ns += period;
  if (next_ns <= t_ns) next_ns = t_ns + period;  // fell behind: do not burst
  return true;
}

std::vector<Packet> Streamer::on_imu(const ImuMeasurement& m, bool airborne) {
  if (!started_) {
    started_ = true;
    next_heartbeat_ns_ = next_highres_ns_ = next_scaled_ns_ = next_raw_ns_ = m.t_ns;
  }
  std::vector<Packet> out;
  auto add = [&](const MessageSpec& spec, const std::vector<std::uint8_t>& payload) {
    out.push_back(Packet{m.t_ns, spec.id, framer_.frame(spec, payload)});
  };
  if (due(config_.heartbeat_hz, next_heartbeat_ns_, m.t_ns)) add(kHeartbeat, pack_heartbeat(config_.mav_type, airborne, airborne));
  pending_fields_ |= m.fields_updated;
  if (config_.highres_imu_hz <= 0 || due(config_.highres_imu_hz, next_highres_ns_, m.t_ns)) {
    ImuMeasurement sent = m;
    sent.fields_updated = pending_fields_;
    pending_fields_ = 0;
    add(kHighresImu, pack_highres_imu(sent));
  }
  if (due(config_.scaled_imu_hz, next_scaled_ns_, m.t_ns)) add(kScaledImu, pack_scaled_imu(m));
  if (due(config_.raw_imu_hz, next_raw_ns_, m.t_ns)) add(kRawImu, pack_raw_imu(m, sim_));
  return out;
}

void append_tlog_record(std::vector<std::uint8_t>& out, std::int64_t utc_ns, std::span<const std::uint8_t> packet) {
  const auto us = static_cast<std::uint64_t>(utc_ns / 1000);
  for (int shift = 56; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(us >> shift));
  out.insert(out.end(), packet.begin(), packet.end());
}

}  // namespace flydar::sim::mavlink
