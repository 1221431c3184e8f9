#pragma once
// One MAVLink frame as it came off the wire, and the encoder that builds frames (for tests, replay
// tools and benchmarks). Wire format: mavlink.io/en/guide/serialization.html.
//
//   MAVLink 1: FE len seq sysid compid msgid payload[len] crc_lo crc_hi
//   MAVLink 2: FD len incompat compat seq sysid compid msgid(3 bytes, LE) payload[len] crc_lo crc_hi
//              [signature, 13 bytes, when incompat & 0x01]
// MAVLink 2 senders drop trailing zero bytes of the payload (never the first byte); receivers
// zero-fill it back to the message's full length.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace flydar::mavlink {

constexpr std::uint8_t kMagicV1 = 0xFE;
constexpr std::uint8_t kMagicV2 = 0xFD;
constexpr std::uint8_t kIncompatSigned = 0x01;  // MAVLINK_IFLAG_SIGNED
constexpr std::size_t kHeaderLenV1 = 6;         // including the start marker
constexpr std::size_t kHeaderLenV2 = 10;
constexpr std::size_t kSignatureLen = 13;
constexpr std::size_t kMaxPayloadLen = 255;

enum class Version : std::uint8_t { V1 = 1, V2 = 2 };

struct Frame {
  Version version = Version::V2;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
  std::uint8_t wire_len = 0;   // payload bytes on the wire (after MAVLink 2 truncation)
  bool signed_frame = false;   // carried a signature (not verified: Flydar does not sign)
  std::array<std::uint8_t, kMaxPayloadLen> payload{};  // zero-filled beyond wire_len
};

struct EncodeOptions {
  Version version = Version::V2;
  bool truncate = true;       // MAVLink 2: drop trailing zero bytes (as senders do)
  bool add_signature = false; // MAVLink 2: set the signed flag and append 13 signature bytes
};

// Builds a complete frame. `crc_extra` is the message's CRC_EXTRA (see messages.hpp). MAVLink 1
// frames carry only msgid 0..255 and the payload as given (no truncation).
std::vector<std::uint8_t> encode_frame(std::uint32_t msgid, std::uint8_t crc_extra,
                                       std::span<const std::uint8_t> payload, std::uint8_t seq,
                                       std::uint8_t sysid, std::uint8_t compid, const EncodeOptions& options = {});

}  // namespace flydar::mavlink
