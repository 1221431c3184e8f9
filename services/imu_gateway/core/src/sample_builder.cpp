#include "flydar/imu_gateway/sample_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flydar::imu {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool same(const Vec3& a, const Vec3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
Vec3 widened(float x, float y, float z) {
  return {static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)};
}
Vec3 scaled(std::int16_t x, std::int16_t y, std::int16_t z, double k) {
  return {x * k, y * k, z * k};
}
float centi_degrees(std::int16_t t) {
  return t == 0 ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(t) * 0.01f;
}
constexpr double kInt16Max = 32767.0;

}  // namespace

SampleBuilder::SampleBuilder(const SampleBuilderConfig& config) : config_(config), clock_(config.clock) {}

std::optional<SampleBuilder::Decoded> SampleBuilder::decode(const mavlink::Frame& frame) const {
  Decoded d{};
  switch (frame.msgid) {
    case mavlink::kMsgHighresImu: {
      const auto m = mavlink::decode_highres_imu(frame);
      d.device_us = m.time_usec;
      d.source = Source::HighresImu;
      d.accel = widened(m.xacc, m.yacc, m.zacc);
      d.gyro = widened(m.xgyro, m.ygyro, m.zgyro);
      d.mag = widened(m.xmag, m.ymag, m.zmag);
      d.fresh = static_cast<std::uint16_t>(m.fields_updated & (kFreshAccel | kFreshGyro | kFreshMag));
      d.temperature_c = m.temperature;
      d.imu_id = m.id;
      return d;
    }
    case mavlink::kMsgScaledImu: {
      const auto m = mavlink::decode_scaled_imu(frame);
      d.device_us = static_cast<std::uint64_t>(m.time_boot_ms) * 1000u;
      d.source = Source::ScaledImu;
      d.accel = scaled(m.xacc, m.yacc, m.zacc, 9.80665e-3);
      d.gyro = scaled(m.xgyro, m.ygyro, m.zgyro, 1e-3);
      d.mag = scaled(m.xmag, m.ymag, m.zmag, 1e-3);
      d.temperature_c = centi_degrees(m.temperature);
      d.imu_id = 0;  // SCALED_IMU is IMU1 by definition
      return d;
    }
    case mavlink::kMsgRawImu: {
      const auto m = mavlink::decode_raw_imu(frame);
      d.device_us = m.time_usec;
      d.source = Source::RawImu;
      d.accel = scaled(m.xacc, m.yacc, m.zacc, config_.raw_accel_m_s2_per_count);
      d.gyro = scaled(m.xgyro, m.ygyro, m.zgyro, config_.raw_gyro_rad_s_per_count);
      d.mag = scaled(m.xmag, m.ymag, m.zmag, config_.raw_mag_gauss_per_count);
      d.temperature_c = centi_degrees(m.temperature);
      d.imu_id = m.id;
      return d;
    }
    default:
      return std::nullopt;
  }
}

bool SampleBuilder::source_allowed(Source s) {
  switch (config_.source) {
    case SourceChoice::HighresImu: return s == Source::HighresImu;
    case SourceChoice::ScaledImu: return s == Source::ScaledImu;
    case SourceChoice::RawImu: return s == Source::RawImu;
    case SourceChoice::Auto: break;
  }
  // Auto: HIGHRES_IMU wins whenever it appears; otherwise the first type seen.
  if (!locked_source_ || (s == Source::HighresImu && *locked_source_ != Source::HighresImu)) {
    if (locked_source_) previous_.reset();  // a different stream: no change-based freshness across
    locked_source_ = s;
  }
  return s == *locked_source_;
}

std::uint16_t SampleBuilder::infer_fresh(const Decoded& d) const {
  if (d.fresh) return *d.fresh;
  if (!previous_) return kFreshAccel | kFreshGyro | kFreshMag;
  std::uint16_t f = 0;
  if (!same(d.accel, previous_->accel)) f |= kFreshAccel;
  if (!same(d.gyro, previous_->gyro)) f |= kFreshGyro;
  if (!same(d.mag, previous_->mag)) f |= kFreshMag;
  return f;
}

SampleBuilder::Result SampleBuilder::reject(const char* reason) {
  ++rejected_[reason];
  return {std::nullopt, reason};
}

SampleBuilder::Result SampleBuilder::add(const mavlink::Frame& frame, std::optional<std::int64_t> arrival_ns) {
  if (config_.sysid != 0 && frame.sysid != config_.sysid) {
    event("other_system");
    return {};
  }
  if (frame.msgid == mavlink::kMsgHeartbeat) {
    ++heartbeats_;
    heartbeat_ = mavlink::decode_heartbeat(frame);
    return {};
  }
  auto decoded = decode(frame);
  if (!decoded) return {};
  Decoded& d = *decoded;
  if (config_.imu_id >= 0 && d.imu_id != config_.imu_id) {
    event("other_imu");
    return {};
  }
  if (!source_allowed(d.source)) {
    event("other_source");
    return {};
  }
  if (!finite(d.gyro) || !finite(d.accel)) return reject("non_finite");
  // A device time beyond 4e15 us (the year 2096 as UNIX time, 127 years since boot) is corrupt:
  // in nanoseconds, and in the clock mapping's differences, it would not fit in 64 bits.
  constexpr std::uint64_t kMaxDeviceUs = 4'000'000'000'000'000;
  if (d.device_us > kMaxDeviceUs) return reject("time_out_of_range");

  if (previous_) {
    const auto dt_us = static_cast<std::int64_t>(d.device_us) - static_cast<std::int64_t>(previous_->device_us);
    if (dt_us < -static_cast<std::int64_t>(config_.reset_jump_s * 1e6)) {
      event("device_reset");
      previous_.reset();
      last_stamp_ns_ = 0;
    } else if (dt_us < 0) {
      return reject("out_of_order");
    } else if (dt_us == 0) {
      return reject("duplicate");
    }
  }

  std::uint16_t fresh = infer_fresh(d);
  if (!finite(d.mag)) {
    ++rejected_["mag_non_finite"];
    fresh = static_cast<std::uint16_t>(fresh & ~kFreshMag);
    d.mag = last_good_mag_;
  } else {
    last_good_mag_ = d.mag;
  }

  const std::int64_t device_ns = static_cast<std::int64_t>(d.device_us) * kNsPerUs;
  const std::int64_t arrival = arrival_ns ? *arrival_ns : device_ns + synthetic_offset_ns_;
  std::int64_t stamp = clock_.update(device_ns, arrival);
  if (last_stamp_ns_ != 0 && stamp <= last_stamp_ns_) {
    // The mapping was refitted backwards by a few microseconds: keep stamps strictly increasing.
    event("stamp_adjusted");
    stamp = last_stamp_ns_ + 1;
  }
  last_stamp_ns_ = stamp;

  ImuSample s;
  s.stamp_ns = stamp;
  s.device_time_us = d.device_us;
  s.seq = next_seq_++;
  s.link_seq = frame.seq;
  s.source = d.source;
  s.gyro = d.gyro;
  s.accel = d.accel;
  s.mag = d.mag;
  s.fresh = fresh;
  s.temperature_c = d.temperature_c;
  // Integer milli-unit messages cannot carry more than 32767 counts.
  double range = config_.gyro_range_rad_s;
  if (d.source == Source::ScaledImu) range = std::min(range, kInt16Max * 1e-3);
  if (d.source == Source::RawImu) range = std::min(range, kInt16Max * config_.raw_gyro_rad_s_per_count);
  s.gyro_range_rad_s = range;
  const double limit = range * (1.0 - config_.clip_margin);
  if (std::abs(d.gyro.x) >= limit) s.gyro_clipping |= kClipX;
  if (std::abs(d.gyro.y) >= limit) s.gyro_clipping |= kClipY;
  if (std::abs(d.gyro.z) >= limit) s.gyro_clipping |= kClipZ;

  previous_ = d;
  return {s, nullptr};
}

}  // namespace flydar::imu
