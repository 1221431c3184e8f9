#include "flydar/ground/ws/client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <random>
#include <stdexcept>

#include "flydar/common/time.hpp"
#include "flydar/ground/base64.hpp"
#include "flydar/ground/ws/handshake.hpp"

namespace flydar::ground::ws {
namespace {
io::Fd connect_to(const std::string& host, std::uint16_t port, std::chrono::milliseconds timeout) {
  in_addr addr{};
  if (::inet_pton(AF_INET, host == "localhost" ? "127.0.0.1" : host.c_str(), &addr) != 1) {
    throw std::runtime_error("WebSocket client: '" + host + "' is not an IPv4 address");
  }
  io::Fd fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!fd.valid()) throw std::runtime_error("WebSocket client: socket(): " + io::errno_text(errno));
  timeval tv{static_cast<time_t>(timeout.count() / 1000), static_cast<suseconds_t>((timeout.count() % 1000) * 1000)};
  ::setsockopt(fd.get(), SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(port);
  sa.sin_addr = addr;
  if (::connect(fd.get(), reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) {
    throw std::runtime_error("WebSocket client: cannot connect to " + host + ":" + std::to_string(port) + ": " +
                             io::errno_text(errno));
  }
  const int one = 1;
  ::setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return fd;
}

void send_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("WebSocket client: send(): " + io::errno_text(errno));
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

// Reads what is there within `timeout_ms`; 0 bytes = timeout, -1 = closed.
long read_some(int fd, std::string& out, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return 0;
  char buf[65536];
  const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
  if (n <= 0) return -1;
  out.append(buf, static_cast<std::size_t>(n));
  return n;
}
}  // namespace

Client::Client(const std::string& host, std::uint16_t port, const std::vector<std::string>& protocols,
               const std::string& path, std::chrono::milliseconds timeout)
    : fd_(connect_to(host, port, timeout)) {
  std::random_device rd;
  mask_state_ = rd();
  std::uint8_t nonce[16];
  for (auto& b : nonce) b = static_cast<std::uint8_t>(rd());
  const std::string key = base64_encode(std::span<const std::uint8_t>(nonce, 16));
  std::string req = "GET " + path + " HTTP/1.1\r\nHost: " + host + ":" + std::to_string(port) +
                    "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: " + key +
                    "\r\nSec-WebSocket-Version: 13\r\n";
  if (!protocols.empty()) {
    req += "Sec-WebSocket-Protocol: ";
    for (std::size_t i = 0; i < protocols.size(); ++i) req += (i ? ", " : "") + protocols[i];
    req += "\r\n";
  }
  req += "\r\n";
  send_all(fd_.get(), req);

  std::string reply;
  const std::int64_t deadline = monotonic_now_ns() + timeout.count() * kNsPerMs;
  std::size_t end = std::string::npos;
  while ((end = reply.find("\r\n\r\n")) == std::string::npos) {
    const int left_ms = static_cast<int>((deadline - monotonic_now_ns()) / kNsPerMs);
    if (left_ms <= 0) throw std::runtime_error("WebSocket client: no handshake reply");
    if (read_some(fd_.get(), reply, left_ms) < 0) {
      throw std::runtime_error("WebSocket client: connection closed during the handshake: " + reply);
    }
  }
  const std::string head = reply.substr(0, end + 2);
  if (head.rfind("HTTP/1.1 101", 0) != 0) throw std::runtime_error("WebSocket client: handshake refused: " + head);
  // Header lookup, case-insensitive on the name.
  auto header = [&](std::string name) -> std::string {
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::size_t pos = head.find("\r\n");
    while (pos != std::string::npos && pos + 2 < head.size()) {
      const std::size_t eol = head.find("\r\n", pos + 2);
      std::string line = head.substr(pos + 2, eol - pos - 2);
      const auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string n = line.substr(0, colon);
        for (auto& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (n == name) {
          std::string v = line.substr(colon + 1);
          while (!v.empty() && v.front() == ' ') v.erase(0, 1);
          return v;
        }
      }
      pos = eol;
    }
    return {};
  };
  if (header("Sec-WebSocket-Accept") != accept_key(key)) {
    throw std::runtime_error("WebSocket client: wrong Sec-WebSocket-Accept in: " + head);
  }
  protocol_ = header("Sec-WebSocket-Protocol");
  parser_.feed(std::string_view(reply).substr(end + 4));
}

void Client::send(Opcode opcode, std::string_view payload, bool fin) {
  mask_state_ = mask_state_ * 1664525u + 1013904223u;
  const MaskKey key{static_cast<std::uint8_t>(mask_state_ >> 24), static_cast<std::uint8_t>(mask_state_ >> 16),
                    static_cast<std::uint8_t>(mask_state_ >> 8), static_cast<std::uint8_t>(mask_state_)};
  send_all(fd_.get(), encode_frame(opcode, payload, fin, key));
}

void Client::send_raw(std::string_view bytes) { send_all(fd_.get(), bytes); }

std::optional<Message> Client::receive(std::chrono::milliseconds timeout) {
  const std::int64_t deadline = monotonic_now_ns() + timeout.count() * kNsPerMs;
  for (;;) {
    if (auto m = parser_.next()) return m;
    if (parser_.failed() || eof_) return std::nullopt;
    const int left_ms = static_cast<int>((deadline - monotonic_now_ns()) / kNsPerMs);
    if (left_ms <= 0) return std::nullopt;
    std::string chunk;
    const long n = read_some(fd_.get(), chunk, left_ms);
    if (n < 0) {
      eof_ = true;
    } else if (n > 0) {
      parser_.feed(chunk);
    }
  }
}

std::string Client::raw_exchange(const std::string& host, std::uint16_t port, const std::string& request,
                                 std::chrono::milliseconds timeout) {
  io::Fd fd = connect_to(host, port, timeout);
  send_all(fd.get(), request);
  std::string reply;
  const std::int64_t deadline = monotonic_now_ns() + timeout.count() * kNsPerMs;
  for (;;) {
    const int left_ms = static_cast<int>((deadline - monotonic_now_ns()) / kNsPerMs);
    if (left_ms <= 0) break;
    if (read_some(fd.get(), reply, left_ms) < 0) break;
  }
  return reply;
}

}  // namespace flydar::ground::ws
