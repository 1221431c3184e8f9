#include "flydar/laser_gateway/protocol.hpp"

#include <cstdio>

namespace flydar::laser {

std::uint8_t request_checksum(std::uint8_t command, std::span<const std::uint8_t> payload) {
  std::uint8_t c = static_cast<std::uint8_t>(kRequestSync ^ command ^ static_cast<std::uint8_t>(payload.size()));
  for (std::uint8_t b : payload) c = static_cast<std::uint8_t>(c ^ b);
  return c;
}

std::vector<std::uint8_t> encode_request(Command command, std::span<const std::uint8_t> payload) {
  const auto cmd = static_cast<std::uint8_t>(command);
  std::vector<std::uint8_t> out{kRequestSync, cmd};
  if ((cmd & kCommandHasPayload) != 0) {
    out.push_back(static_cast<std::uint8_t>(payload.size()));
    out.insert(out.end(), payload.begin(), payload.end());
    out.push_back(request_checksum(cmd, payload));
  }
  return out;
}

std::vector<std::uint8_t> encode_express_scan(std::uint8_t working_mode, std::uint16_t flags, std::uint16_t param) {
  const std::uint8_t payload[5] = {working_mode, static_cast<std::uint8_t>(flags & 0xFF),
                                   static_cast<std::uint8_t>(flags >> 8), static_cast<std::uint8_t>(param & 0xFF),
                                   static_cast<std::uint8_t>(param >> 8)};
  return encode_request(Command::ExpressScan, payload);
}

std::optional<Descriptor> parse_descriptor(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < kDescriptorSize || bytes[0] != kResponseSync1 || bytes[1] != kResponseSync2) return std::nullopt;
  const std::uint32_t word = read_u32(bytes.data() + 2);
  Descriptor d;
  d.size = word & 0x3FFFFFFFu;
  d.mode = static_cast<std::uint8_t>(word >> 30);
  d.type = bytes[6];
  return d;
}

std::array<std::uint8_t, kDescriptorSize> encode_descriptor(const Descriptor& d) {
  const std::uint32_t word = (d.size & 0x3FFFFFFFu) | (static_cast<std::uint32_t>(d.mode & 0x3) << 30);
  return {kResponseSync1,
          kResponseSync2,
          static_cast<std::uint8_t>(word & 0xFF),
          static_cast<std::uint8_t>((word >> 8) & 0xFF),
          static_cast<std::uint8_t>((word >> 16) & 0xFF),
          static_cast<std::uint8_t>(word >> 24),
          d.type};
}

std::optional<ExpectedShape> expected_shape(std::uint8_t type) {
  switch (static_cast<AnswerType>(type)) {
    case AnswerType::DeviceInfo: return ExpectedShape{kDeviceInfoSize, 0};
    case AnswerType::DeviceHealth: return ExpectedShape{kDeviceHealthSize, 0};
    case AnswerType::SampleRate: return ExpectedShape{kSampleRateSize, 0};
    case AnswerType::Measurement: return ExpectedShape{5, 1};
    case AnswerType::CapsuleLegacy: return ExpectedShape{84, 1};
    case AnswerType::MeasurementHq: return ExpectedShape{781, 1};  // 1 sync + 8 timestamp + 96 x 8 + CRC32
    case AnswerType::CapsuleUltra: return ExpectedShape{132, 1};
    case AnswerType::CapsuleDense: return ExpectedShape{84, 1};
  }
  return std::nullopt;
}

std::string DeviceInfo::serial_hex() const {
  std::string s;
  char buf[3];
  for (std::uint8_t b : serial) {
    std::snprintf(buf, sizeof buf, "%02X", b);
    s += buf;
  }
  return s;
}

std::string DeviceInfo::describe() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "model 0x%02X, firmware %u.%02u, hardware %u, serial ", model, firmware_major,
                firmware_minor, hardware);
  return buf + serial_hex();
}

std::optional<DeviceInfo> parse_device_info(std::span<const std::uint8_t> payload) {
  if (payload.size() < kDeviceInfoSize) return std::nullopt;
  DeviceInfo info;
  info.model = payload[0];
  info.firmware_minor = payload[1];  // firmware_version u16: minor in the low byte
  info.firmware_major = payload[2];
  info.hardware = payload[3];
  for (std::size_t i = 0; i < 16; ++i) info.serial[i] = payload[4 + i];
  return info;
}

std::optional<DeviceHealth> parse_device_health(std::span<const std::uint8_t> payload) {
  if (payload.size() < kDeviceHealthSize || payload[0] > 2) return std::nullopt;
  DeviceHealth h;
  h.status = static_cast<HealthStatus>(payload[0]);
  h.error_code = read_u16(payload.data() + 1);
  return h;
}

std::optional<SampleRate> parse_sample_rate(std::span<const std::uint8_t> payload) {
  if (payload.size() < kSampleRateSize) return std::nullopt;
  return SampleRate{read_u16(payload.data()), read_u16(payload.data() + 2)};
}

}  // namespace flydar::laser
