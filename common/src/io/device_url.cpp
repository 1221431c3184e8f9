#include "flydar/common/io/device_url.hpp"

#include <charconv>

namespace flydar::io {
namespace {
bool parse_uint(const std::string& s, std::uint64_t max, std::uint64_t& out) {
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && out <= max;
}
bool fail(std::string* error, const std::string& text) {
  if (error) *error = text;
  return false;
}
bool parse_host_port(const std::string& rest, DeviceUrl& u, bool host_required, std::string* error) {
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) return fail(error, "'" + u.original + "': expected host:port");
  u.host = rest.substr(0, colon);
  if (u.host.size() >= 2 && u.host.front() == '[' && u.host.back() == ']') u.host = u.host.substr(1, u.host.size() - 2);
  std::uint64_t port = 0;
  if (!parse_uint(rest.substr(colon + 1), 65535, port) || port == 0)
    return fail(error, "'" + u.original + "': port must be 1..65535");
  u.port = static_cast<std::uint16_t>(port);
  if (host_required && u.host.empty()) return fail(error, "'" + u.original + "': a remote host is required");
  return true;
}
bool parse_serial(const std::string& rest, DeviceUrl& u, std::uint32_t default_baud, std::string* error) {
  u.kind = DeviceUrl::Kind::Serial;
  u.path = rest;
  u.baud = default_baud;
  const auto colon = rest.rfind(':');
  if (colon != std::string::npos) {
    std::uint64_t baud = 0;
    if (!parse_uint(rest.substr(colon + 1), 20'000'000, baud) || baud == 0)
      return fail(error, "'" + u.original + "': baud rate must be a positive integer");
    u.path = rest.substr(0, colon);
    u.baud = static_cast<std::uint32_t>(baud);
  }
  if (u.path.empty()) return fail(error, "'" + u.original + "': missing device path");
  return true;
}
}  // namespace

std::optional<DeviceUrl> parse_device_url(const std::string& text, std::uint32_t default_baud, std::string* error) {
  DeviceUrl u;
  u.original = text;
  auto starts = [&](const char* p) { return text.rfind(p, 0) == 0; };
  bool ok;
  if (starts("udp://") || starts("udpin://")) {
    u.kind = DeviceUrl::Kind::UdpIn;
    ok = parse_host_port(text.substr(text.find("://") + 3), u, false, error);
  } else if (starts("udpout://")) {
    u.kind = DeviceUrl::Kind::UdpOut;
    ok = parse_host_port(text.substr(9), u, true, error);
  } else if (starts("serial://")) {
    ok = parse_serial(text.substr(9), u, default_baud, error);
  } else if (starts("file://")) {
    u.kind = DeviceUrl::Kind::File;
    u.path = text.substr(7);
    ok = !u.path.empty() || fail(error, "'" + text + "': missing file path");
  } else if (starts("/dev/")) {
    ok = parse_serial(text, u, default_baud, error);
  } else if (text.find("://") != std::string::npos) {
    ok = fail(error, "'" + text + "': unknown scheme (udp://, udpin://, udpout://, serial://, file://)");
  } else {
    u.kind = DeviceUrl::Kind::File;
    u.path = text;
    ok = !text.empty() || fail(error, "empty device name");
  }
  if (!ok) return std::nullopt;
  return u;
}

}  // namespace flydar::io
