#pragma once
// WebSocket framing (RFC 6455 section 5): frame headers, masking, and an incremental parser that
// reassembles fragmented messages and enforces the protocol's rules:
//  - reserved bits must be 0 (no extension is negotiated), opcodes other than 0, 1, 2, 8, 9, 10 fail;
//  - frames from a client must be masked, frames from a server must not be (section 5.1);
//  - payload lengths use the minimal encoding, 64-bit lengths have the top bit clear (5.2);
//  - control frames are at most 125 bytes and never fragmented (5.5); they may arrive between the
//    fragments of a data message;
//  - continuation frames only inside a fragmented message, no new data frame inside one (5.4);
//  - text messages are valid UTF-8 (8.1), close payloads are empty or a valid code plus UTF-8 (7.4).
// A violation gives an error with the close status to send (1002 protocol error, 1007 invalid
// payload, 1009 message too big); the connection is then failed (section 7.1.7).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace flydar::ground::ws {

enum class Opcode : std::uint8_t { Continuation = 0x0, Text = 0x1, Binary = 0x2, Close = 0x8, Ping = 0x9, Pong = 0xA };

// Close status codes (RFC 6455 section 7.4.1).
namespace close_code {
constexpr std::uint16_t kNormal = 1000;
constexpr std::uint16_t kGoingAway = 1001;
constexpr std::uint16_t kProtocolError = 1002;
constexpr std::uint16_t kUnsupportedData = 1003;
constexpr std::uint16_t kInvalidPayload = 1007;
constexpr std::uint16_t kPolicyViolation = 1008;
constexpr std::uint16_t kMessageTooBig = 1009;
constexpr std::uint16_t kInternalError = 1011;
}  // namespace close_code

using MaskKey = std::array<std::uint8_t, 4>;

// Header of one frame carrying `payload_size` bytes (2, 4, 8 or 10 (+4 masked) bytes).
std::string frame_header(Opcode opcode, std::size_t payload_size, bool fin = true,
                         const std::optional<MaskKey>& mask = std::nullopt);
// A whole frame; masked (client to server) when `mask` is given.
std::string encode_frame(Opcode opcode, std::string_view payload, bool fin = true,
                         const std::optional<MaskKey>& mask = std::nullopt);
// Close frame payload: 2-byte code (network order) + reason (truncated to fit 123 bytes).
std::string close_payload(std::uint16_t code, std::string_view reason);
// XORs `data` with the key, starting at key byte `offset % 4`.
void apply_mask(char* data, std::size_t size, const MaskKey& key, std::size_t offset = 0);
bool valid_utf8(std::string_view text);

// One complete message (data messages reassembled) or control frame.
struct Message {
  Opcode opcode = Opcode::Text;   // Text, Binary, Close, Ping or Pong
  std::string payload;            // unmasked; for Close: the reason only
  std::uint16_t close_code = 0;   // Close: the peer's code (1005 "no status" if it sent none)
};

class FrameParser {
 public:
  enum class Side { Server, Client };  // Server: parses frames from clients (must be masked)
  FrameParser(Side side, std::size_t max_message_bytes) : side_(side), max_message_(max_message_bytes) {}

  // Appends received bytes.
  void feed(std::string_view bytes) { buffer_.append(bytes); }
  // The next complete message, or nullopt when more bytes are needed or an error occurred.
  std::optional<Message> next();

  bool failed() const { return error_code_ != 0; }
  std::uint16_t error_code() const { return error_code_; }  // close status to send
  const std::string& error() const { return error_; }
  std::size_t buffered() const { return buffer_.size(); }

 private:
  std::optional<Message> fail(std::uint16_t code, std::string what);
  Side side_;
  std::size_t max_message_;
  std::string buffer_;
  std::size_t pos_ = 0;                    // parse position in buffer_
  bool in_message_ = false;                // a fragmented data message is open
  Opcode message_opcode_ = Opcode::Text;
  std::string message_;
  std::uint16_t error_code_ = 0;
  std::string error_;
};

}  // namespace flydar::ground::ws
