#pragma once
// UDP datagram sockets (IPv4): bind to receive, send to a fixed peer or reply to the last sender.
#include <netinet/in.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "flydar/common/io/fd.hpp"

namespace flydar::io {

struct UdpEndpoint {
  std::string host;      // dotted IPv4 or a name; "" or "0.0.0.0" = any
  std::uint16_t port = 0;
  std::string str() const { return (host.empty() ? "0.0.0.0" : host) + ":" + std::to_string(port); }
};

class UdpSocket {
 public:
  // Binds to `local` (port 0 = ephemeral). nullopt + error text on failure.
  static std::optional<UdpSocket> bind(const UdpEndpoint& local, std::string* error = nullptr);
  // Sets the default destination for send().
  bool connect(const UdpEndpoint& remote, std::string* error = nullptr);

  // Receives one datagram (truncated to buf), remembering its sender.
  IoResult receive(std::span<std::uint8_t> buf, int timeout_ms);
  // Sends to the connected peer, else to the last sender; Error if neither is known.
  IoResult send(std::span<const std::uint8_t> data);
  IoResult send_to(std::span<const std::uint8_t> data, const UdpEndpoint& remote);
  std::uint16_t local_port() const;
  int fd() const { return fd_.get(); }
  bool has_peer() const { return connected_ || have_sender_; }

 private:
  explicit UdpSocket(Fd fd) : fd_(std::move(fd)) {}
  Fd fd_;
  bool connected_ = false;
  bool have_sender_ = false;
  sockaddr_in last_sender_{};
};

bool resolve_ipv4(const UdpEndpoint& ep, sockaddr_in& out, std::string* error);

}  // namespace flydar::io
