#pragma once
// A minimal blocking WebSocket client (RFC 6455): connects over TCP, performs the opening
// handshake (checking Sec-WebSocket-Accept), sends masked frames, receives and reassembles
// messages. For tests and probes of the server; not used by the ground station itself.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flydar/common/io/fd.hpp"
#include "flydar/ground/ws/frame.hpp"

namespace flydar::ground::ws {

class Client {
 public:
  // Connects to host:port (IPv4) and completes the handshake offering `protocols`; throws
  // std::runtime_error naming what failed (connection, HTTP status, wrong accept key).
  Client(const std::string& host, std::uint16_t port, const std::vector<std::string>& protocols = {},
         const std::string& path = "/", std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

  // The subprotocol the server selected ("" if none).
  const std::string& protocol() const { return protocol_; }
  // Sends one masked frame.
  void send(Opcode opcode, std::string_view payload, bool fin = true);
  // Sends bytes as they are (for malformed frames in tests).
  void send_raw(std::string_view bytes);
  // The next message or control frame; nullopt on timeout or when the connection ended.
  std::optional<Message> receive(std::chrono::milliseconds timeout);
  // True once the server closed the TCP connection.
  bool eof() const { return eof_; }
  const FrameParser& parser() const { return parser_; }

  // Sends `request` as it is to host:port and returns the whole reply until the server closes
  // (for handshake rejections).
  static std::string raw_exchange(const std::string& host, std::uint16_t port, const std::string& request,
                                  std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));

 private:
  io::Fd fd_;
  std::string protocol_;
  FrameParser parser_{FrameParser::Side::Client, 64u << 20};
  bool eof_ = false;
  std::uint32_t mask_state_ = 0x12345678u;
};

}  // namespace flydar::ground::ws
