#pragma once
// MAVLink checksum: CRC-16/MCRF4XX (the "X.25" CRC of the MAVLink specification): polynomial
// 0x1021 reflected, initial value 0xFFFF, no final XOR. Each frame's checksum covers every byte
// after the start marker up to the end of the payload, then the message's CRC_EXTRA byte.
// Source: mavlink.io/en/guide/serialization.html ("Checksum").
#include <cstddef>
#include <cstdint>
#include <span>

namespace flydar::mavlink {

constexpr std::uint16_t kCrcInit = 0xFFFF;

constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (static_cast<std::uint16_t>(tmp) << 8) ^
                                    (static_cast<std::uint16_t>(tmp) << 3) ^ (tmp >> 4));
}

constexpr std::uint16_t crc_accumulate(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrcInit) {
  for (std::uint8_t b : bytes) crc = crc_accumulate(b, crc);
  return crc;
}

}  // namespace flydar::mavlink
