#pragma once
// Encodes synthetic IMU samples as a PX4-like MAVLink stream (HIGHRES_IMU + a 1 Hz HEARTBEAT),
// for tests and benchmarks of the offline and live paths.
#include <cstdint>
#include <vector>

#include "flydar/imu_gateway/messages.hpp"
#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate::testing {

inline mavlink::HighresImu to_highres(const ImuInput& s, std::uint64_t boot_offset_us = 0) {
  mavlink::HighresImu m;
  m.time_usec = static_cast<std::uint64_t>(s.t_ns / 1000) + boot_offset_us;
  m.xacc = static_cast<float>(s.accel_x);
  m.yacc = static_cast<float>(s.accel_y);
  m.zacc = static_cast<float>(s.accel_z);
  m.zgyro = static_cast<float>(s.gyro_z_rad_s);
  m.xmag = static_cast<float>(s.mag_x);
  m.ymag = static_cast<float>(s.mag_y);
  m.zmag = static_cast<float>(s.mag_z);
  m.temperature = 35.0f;
  m.fields_updated = static_cast<std::uint16_t>(0x003F | (s.mag_fresh ? 0x01C0 : 0));
  return m;
}

// Frames (one vector per IMU sample; a HEARTBEAT precedes every 200th).
inline std::vector<std::vector<std::uint8_t>> encode_stream(const std::vector<ImuInput>& samples,
                                                            const mavlink::EncodeOptions& options = {}) {
  std::vector<std::vector<std::uint8_t>> out;
  std::uint8_t seq = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    std::vector<std::uint8_t> bytes;
    if (i % 200 == 0) {
      mavlink::Heartbeat hb;
      hb.autopilot = 12;
      bytes = mavlink::encode_message(hb, seq++, 1, 1, options);
    }
    const auto f = mavlink::encode_message(to_highres(samples[i]), seq++, 1, 1, options);
    bytes.insert(bytes.end(), f.begin(), f.end());
    out.push_back(std::move(bytes));
  }
  return out;
}

}  // namespace flydar::rate::testing
