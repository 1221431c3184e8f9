#pragma once
// The gateway's output, independent of DDS (the node converts it to flydar::msg::ImuSample).
#include <cstdint>

namespace flydar::imu {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

enum class Source : std::uint8_t { HighresImu, ScaledImu, RawImu, Simulator };

// Bits of ImuSample::fresh and ::gyro_clipping (as idl/Imu.idl).
constexpr std::uint16_t kFreshAccel = 0x0007;
constexpr std::uint16_t kFreshGyro = 0x0038;
constexpr std::uint16_t kFreshMag = 0x01C0;
constexpr std::uint8_t kClipX = 0x01, kClipY = 0x02, kClipZ = 0x04;

struct ImuSample {
  std::int64_t stamp_ns = 0;         // measurement instant, host clock (mapped from device time)
  std::uint64_t device_time_us = 0;  // PX4 time_usec (or time_boot_ms * 1000)
  std::uint32_t seq = 0;             // +1 per sample the gateway publishes
  std::uint8_t link_seq = 0;         // MAVLink sequence number of the frame
  Source source = Source::HighresImu;
  Vec3 gyro;    // rad/s, body FRD
  Vec3 accel;   // m/s^2, body FRD
  Vec3 mag;     // gauss, body FRD
  std::uint16_t fresh = 0;           // kFresh* bits
  std::uint8_t gyro_clipping = 0;    // kClip* bits
  double gyro_range_rad_s = 0;
  float temperature_c = 0;           // NaN if unknown
};

}  // namespace flydar::imu
