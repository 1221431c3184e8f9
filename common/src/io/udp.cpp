#include "flydar/common/io/udp.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace flydar::io {

bool resolve_ipv4(const UdpEndpoint& ep, sockaddr_in& out, std::string* error) {
  std::memset(&out, 0, sizeof out);
  out.sin_family = AF_INET;
  out.sin_port = htons(ep.port);
  if (ep.host.empty()) {
    out.sin_addr.s_addr = htonl(INADDR_ANY);
    return true;
  }
  if (::inet_pton(AF_INET, ep.host.c_str(), &out.sin_addr) == 1) return true;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const int rc = ::getaddrinfo(ep.host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || !res) {
    if (error) *error = "cannot resolve '" + ep.host + "': " + ::gai_strerror(rc);
    return false;
  }
  out.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  ::freeaddrinfo(res);
  return true;
}

std::optional<UdpSocket> UdpSocket::bind(const UdpEndpoint& local, std::string* error) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (error) *error = "socket: " + errno_text(errno);
    return std::nullopt;
  }
  Fd owned(fd);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  const int rcvbuf = 4 << 20;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
  sockaddr_in addr{};
  if (!resolve_ipv4(local, addr, error)) return std::nullopt;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    if (error) *error = "bind " + local.str() + ": " + errno_text(errno);
    return std::nullopt;
  }
  return UdpSocket(std::move(owned));
}

bool UdpSocket::connect(const UdpEndpoint& remote, std::string* error) {
  sockaddr_in addr{};
  if (!resolve_ipv4(remote, addr, error)) return false;
  if (::connect(fd_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    if (error) *error = "connect " + remote.str() + ": " + errno_text(errno);
    return false;
  }
  connected_ = true;
  return true;
}

IoResult UdpSocket::receive(std::span<std::uint8_t> buf, int timeout_ms) {
  pollfd p{fd_.get(), POLLIN, 0};
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  if (r < 0) return {IoStatus::Error, 0, "poll: " + errno_text(errno)};
  if (r == 0) return {IoStatus::Timeout, 0, {}};
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t n = ::recvfrom(fd_.get(), buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return {IoStatus::Timeout, 0, {}};
    if (errno == ECONNREFUSED) return {IoStatus::Timeout, 0, "peer port closed"};  // ICMP from a connected peer
    return {IoStatus::Error, 0, "recvfrom: " + errno_text(errno)};
  }
  last_sender_ = from;
  have_sender_ = true;
  return {IoStatus::Ok, static_cast<std::size_t>(n), {}};
}

IoResult UdpSocket::send(std::span<const std::uint8_t> data) {
  ssize_t n;
  if (connected_) {
    n = ::send(fd_.get(), data.data(), data.size(), 0);
  } else if (have_sender_) {
    n = ::sendto(fd_.get(), data.data(), data.size(), 0, reinterpret_cast<const sockaddr*>(&last_sender_),
                 sizeof last_sender_);
  } else {
    return {IoStatus::Error, 0, "no peer to send to yet"};
  }
  if (n < 0) {
    if (errno == ECONNREFUSED) return {IoStatus::Closed, 0, "peer port closed"};
    return {IoStatus::Error, 0, "send: " + errno_text(errno)};
  }
  return {IoStatus::Ok, static_cast<std::size_t>(n), {}};
}

IoResult UdpSocket::send_to(std::span<const std::uint8_t> data, const UdpEndpoint& remote) {
  sockaddr_in addr{};
  std::string err;
  if (!resolve_ipv4(remote, addr, &err)) return {IoStatus::Error, 0, err};
  const ssize_t n =
      ::sendto(fd_.get(), data.data(), data.size(), 0, reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  if (n < 0) return {IoStatus::Error, 0, "sendto: " + errno_text(errno)};
  return {IoStatus::Ok, static_cast<std::size_t>(n), {}};
}

std::uint16_t UdpSocket::local_port() const {
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  if (::getsockname(fd_.get(), reinterpret_cast<sockaddr*>(&addr), &len) != 0) return 0;
  return ntohs(addr.sin_port);
}

}  // namespace flydar::io
