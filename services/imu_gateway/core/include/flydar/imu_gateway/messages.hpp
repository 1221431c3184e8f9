#pragma once
// The MAVLink messages the IMU gateway reads, from the common message set (common.xml):
// HEARTBEAT (0), SCALED_IMU (26), RAW_IMU (27), HIGHRES_IMU (105). Payload layouts follow the
// specification's wire order (fields sorted by size, extension fields appended in XML order),
// little-endian. Decoders take a zero-filled payload (Frame::payload) and cannot fail.
#include <cstdint>
#include <optional>
#include <vector>

#include "flydar/imu_gateway/frame.hpp"

namespace flydar::mavlink {

struct MessageInfo {
  std::uint32_t id;
  const char* name;
  std::uint8_t crc_extra;
  std::uint8_t min_len;  // payload without extension fields (what MAVLink 1 carries)
  std::uint8_t max_len;  // payload with every extension field
};

// nullptr for a message the gateway does not know.
const MessageInfo* find_message(std::uint32_t msgid);

constexpr std::uint32_t kMsgHeartbeat = 0;
constexpr std::uint32_t kMsgScaledImu = 26;
constexpr std::uint32_t kMsgRawImu = 27;
constexpr std::uint32_t kMsgHighresImu = 105;

struct Heartbeat {
  std::uint32_t custom_mode = 0;
  std::uint8_t type = 0;            // MAV_TYPE
  std::uint8_t autopilot = 0;       // MAV_AUTOPILOT (12 = PX4)
  std::uint8_t base_mode = 0;
  std::uint8_t system_status = 0;
  std::uint8_t mavlink_version = 3;
};

// HIGHRES_IMU: SI units, body FRD.
struct HighresImu {
  std::uint64_t time_usec = 0;      // us since boot (or UNIX epoch)
  float xacc = 0, yacc = 0, zacc = 0;     // m/s^2
  float xgyro = 0, ygyro = 0, zgyro = 0;  // rad/s
  float xmag = 0, ymag = 0, zmag = 0;     // gauss
  float abs_pressure = 0, diff_pressure = 0, pressure_alt = 0;  // hPa, hPa, m
  float temperature = 0;            // degC
  std::uint16_t fields_updated = 0; // bit 0-2 acc, 3-5 gyro, 6-8 mag, 9-12 pressure/alt/temp
  std::uint8_t id = 0;              // extension: IMU instance (0 = IMU1)
};

// SCALED_IMU: integer milli-units.
struct ScaledImu {
  std::uint32_t time_boot_ms = 0;
  std::int16_t xacc = 0, yacc = 0, zacc = 0;     // mG
  std::int16_t xgyro = 0, ygyro = 0, zgyro = 0;  // mrad/s
  std::int16_t xmag = 0, ymag = 0, zmag = 0;     // mgauss
  std::int16_t temperature = 0;                  // extension: cdegC, 0 = not provided
};

// RAW_IMU: raw sensor counts (scale factors are configuration).
struct RawImu {
  std::uint64_t time_usec = 0;
  std::int16_t xacc = 0, yacc = 0, zacc = 0;
  std::int16_t xgyro = 0, ygyro = 0, zgyro = 0;
  std::int16_t xmag = 0, ymag = 0, zmag = 0;
  std::uint8_t id = 0;                           // extension
  std::int16_t temperature = 0;                  // extension: cdegC, 0 = not provided
};

Heartbeat decode_heartbeat(const Frame& f);
HighresImu decode_highres_imu(const Frame& f);
ScaledImu decode_scaled_imu(const Frame& f);
RawImu decode_raw_imu(const Frame& f);

// Full-length payloads (the frame encoder truncates them for MAVLink 2).
std::vector<std::uint8_t> encode_payload(const Heartbeat& m);
std::vector<std::uint8_t> encode_payload(const HighresImu& m);
std::vector<std::uint8_t> encode_payload(const ScaledImu& m);
std::vector<std::uint8_t> encode_payload(const RawImu& m);

// A whole frame for one of the messages above.
template <typename M>
std::vector<std::uint8_t> encode_message(const M& m, std::uint8_t seq, std::uint8_t sysid = 1,
                                         std::uint8_t compid = 1, const EncodeOptions& options = {});

}  // namespace flydar::mavlink
