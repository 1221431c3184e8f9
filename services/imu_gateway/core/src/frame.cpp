#include "flydar/imu_gateway/frame.hpp"

#include "flydar/imu_gateway/crc.hpp"

namespace flydar::mavlink {

std::vector<std::uint8_t> encode_frame(std::uint32_t msgid, std::uint8_t crc_extra,
                                       std::span<const std::uint8_t> payload, std::uint8_t seq,
                                       std::uint8_t sysid, std::uint8_t compid, const EncodeOptions& options) {
  std::size_t len = std::min(payload.size(), kMaxPayloadLen);
  std::vector<std::uint8_t> out;
  if (options.version == Version::V1) {
    out = {kMagicV1, static_cast<std::uint8_t>(len), seq, sysid, compid, static_cast<std::uint8_t>(msgid & 0xFF)};
  } else {
    if (options.truncate) {
      while (len > 1 && payload[len - 1] == 0) --len;  // the first byte is never truncated
    }
    const std::uint8_t incompat = options.add_signature ? kIncompatSigned : 0;
    out = {kMagicV2,
           static_cast<std::uint8_t>(len),
           incompat,
           0,
           seq,
           sysid,
           compid,
           static_cast<std::uint8_t>(msgid & 0xFF),
           static_cast<std::uint8_t>((msgid >> 8) & 0xFF),
           static_cast<std::uint8_t>((msgid >> 16) & 0xFF)};
  }
  out.insert(out.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(len));
  std::uint16_t crc = crc_accumulate(std::span<const std::uint8_t>(out).subspan(1));
  crc = crc_accumulate(crc_extra, crc);
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  if (options.version == Version::V2 && options.add_signature) {
    // link id, 6-byte timestamp, 6-byte signature: arbitrary here (Flydar does not verify them).
    for (std::size_t i = 0; i < kSignatureLen; ++i) out.push_back(static_cast<std::uint8_t>(0xA0 + i));
  }
  return out;
}

}  // namespace flydar::mavlink
