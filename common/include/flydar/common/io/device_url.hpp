#pragma once
// Device names as MAVSDK and QGroundControl users write them:
//   udp://[host]:port       listen on a UDP port (host: local address to bind; empty = any)
//   udpin://[host]:port     same as udp://
//   udpout://host:port      send to a remote host and port (and read its replies)
//   serial:///dev/ttyACM0[:baud]   a serial device; baud defaults to the caller's default
//   /dev/ttyUSB0[:baud]     a bare device path is a serial port
//   file:///path or a plain path to a regular file: a recorded stream
#include <cstdint>
#include <optional>
#include <string>

namespace flydar::io {

struct DeviceUrl {
  enum class Kind { UdpIn, UdpOut, Serial, File };
  Kind kind = Kind::File;
  std::string host;          // UDP
  std::uint16_t port = 0;    // UDP
  std::string path;          // serial device or file
  std::uint32_t baud = 0;    // serial
  std::string original;
};

// Parses `text`; nullopt and an explanation in *error if it is malformed.
std::optional<DeviceUrl> parse_device_url(const std::string& text, std::uint32_t default_baud,
                                          std::string* error = nullptr);

}  // namespace flydar::io
