#pragma once
// The RPLIDAR serial protocol (Slamtec, "RPLIDAR Interface Protocol and Application Notes";
// field layouts cross-checked against the Slamtec SDK's protocol headers, sl_lidar_cmd.h):
// requests, response descriptors, and the single-response payloads (device info, health, sample
// rate). Measurement frames (standard nodes, capsules) are in frames.hpp.
//
//   request:     A5 cmd                                    (commands without payload)
//                A5 cmd size payload[size] checksum        (cmd bit 7 set; checksum = XOR of all bytes before it)
//   descriptor:  A5 5A  [size:30 | mode:2] (little-endian u32)  type
//                mode 0: one response of `size` bytes follows; mode 1: frames of `size` bytes follow
//                until the next STOP/RESET.
// Multi-byte fields are little-endian. Pure functions; no I/O.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace flydar::laser {

inline constexpr std::uint8_t kRequestSync = 0xA5;
inline constexpr std::uint8_t kResponseSync1 = 0xA5;
inline constexpr std::uint8_t kResponseSync2 = 0x5A;
inline constexpr std::uint8_t kCommandHasPayload = 0x80;

enum class Command : std::uint8_t {
  Stop = 0x25,           // no response; the device stops scanning within 1 ms
  Reset = 0x40,          // no response; the device reboots (2 ms), may print a text banner
  Scan = 0x20,           // standard scan: descriptor type 0x81, 5-byte nodes
  ForceScan = 0x21,      // as Scan, without waiting for a stable motor speed
  ExpressScan = 0x82,    // payload 5 bytes; capsules (type 0x82 legacy, 0x84 ultra, 0x85 dense)
  GetInfo = 0x50,        // type 0x04, 20 bytes
  GetHealth = 0x52,      // type 0x06, 3 bytes
  GetSampleRate = 0x59,  // type 0x15, 4 bytes
};

enum class AnswerType : std::uint8_t {
  DeviceInfo = 0x04,
  DeviceHealth = 0x06,
  SampleRate = 0x15,
  Measurement = 0x81,       // standard 5-byte nodes
  CapsuleLegacy = 0x82,     // express legacy capsules, 84 bytes, 32 samples
  MeasurementHq = 0x83,     // HQ nodes with CRC32 (not used by this client)
  CapsuleUltra = 0x84,      // ultra capsules, 132 bytes, 96 samples (the A3's 16 kHz modes)
  CapsuleDense = 0x85,      // dense capsules, 84 bytes, 40 samples
};

// Builds a request. `payload` is only sent for commands with bit 7 set (then with size and checksum).
std::vector<std::uint8_t> encode_request(Command command, std::span<const std::uint8_t> payload = {});
// EXPRESS_SCAN with its 5-byte payload: working mode (0 = legacy capsules; otherwise the id of a
// device scan mode, e.g. an ultra-capsule mode), working flags and a parameter (both 0 normally).
std::vector<std::uint8_t> encode_express_scan(std::uint8_t working_mode, std::uint16_t flags = 0,
                                              std::uint16_t param = 0);
// XOR checksum of a request with payload: A5 ^ cmd ^ size ^ payload bytes.
std::uint8_t request_checksum(std::uint8_t command, std::span<const std::uint8_t> payload);

inline constexpr std::size_t kDescriptorSize = 7;
struct Descriptor {
  std::uint32_t size = 0;  // 30 bits: response or frame length, bytes
  std::uint8_t mode = 0;   // 2 bits: 0 single response, 1 multiple (streamed frames)
  std::uint8_t type = 0;   // AnswerType
  bool operator==(const Descriptor&) const = default;
};
// Decodes 7 bytes; nullopt unless they start with A5 5A.
std::optional<Descriptor> parse_descriptor(std::span<const std::uint8_t> bytes);
std::array<std::uint8_t, kDescriptorSize> encode_descriptor(const Descriptor& d);

// The (size, mode) a well-formed descriptor of each known type carries; nullopt for unknown types.
struct ExpectedShape {
  std::uint32_t size;
  std::uint8_t mode;
};
std::optional<ExpectedShape> expected_shape(std::uint8_t type);

struct DeviceInfo {
  std::uint8_t model = 0;
  std::uint8_t firmware_major = 0;
  std::uint8_t firmware_minor = 0;
  std::uint8_t hardware = 0;
  std::array<std::uint8_t, 16> serial{};
  std::string serial_hex() const;  // 32 upper-case hex digits, as Slamtec tools print it
  std::string describe() const;    // "model 0x61, firmware 1.29, hardware 6, serial ..."
};
inline constexpr std::size_t kDeviceInfoSize = 20;
std::optional<DeviceInfo> parse_device_info(std::span<const std::uint8_t> payload);

enum class HealthStatus : std::uint8_t { Good = 0, Warning = 1, Error = 2 };
struct DeviceHealth {
  HealthStatus status = HealthStatus::Good;
  std::uint16_t error_code = 0;
};
inline constexpr std::size_t kDeviceHealthSize = 3;
std::optional<DeviceHealth> parse_device_health(std::span<const std::uint8_t> payload);

struct SampleRate {
  std::uint16_t standard_us = 0;  // time per sample in standard scan, us
  std::uint16_t express_us = 0;   // time per sample in express scan, us
};
inline constexpr std::size_t kSampleRateSize = 4;
std::optional<SampleRate> parse_sample_rate(std::span<const std::uint8_t> payload);

inline std::uint16_t read_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t read_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

}  // namespace flydar::laser
