#pragma once
// Base64 (RFC 4648 section 4, standard alphabet, '=' padding): the WebSocket handshake's accept key
// and the `data` field of Foxglove's JSON-encoded messages (foxglove.Grid).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace flydar::ground {

std::string base64_encode(std::span<const std::uint8_t> bytes);
inline std::string base64_encode(std::string_view bytes) {
  return base64_encode(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}
// nullopt for text that is not canonical padded base64 (wrong length, stray characters).
std::optional<std::vector<std::uint8_t>> base64_decode(std::string_view text);

}  // namespace flydar::ground
