#pragma once
// Byte sources of the IMU gateway node: a serial port (any baud, reopened when it goes away),
// a UDP port we listen on, a UDP peer we send to (with a 1 Hz HEARTBEAT so an autopilot starts
// streaming to us, as a ground station does). Files are read by the node itself (replay).
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flydar/common/io/device_url.hpp"
#include "flydar/common/io/fd.hpp"
#include "udp_batch.hpp"

namespace flydar::imu {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Waits up to timeout_ms; Ok with count > 0, Timeout, or Closed/Error (the node reopens).
  virtual io::IoResult read(std::span<std::uint8_t> buf, int timeout_ms) = 0;
  // Waits up to timeout_ms, then takes what is already there without waiting again (UDP: every
  // queued datagram, each with its kernel receive time; others: one read() stamped now). Appends
  // chunks of `buf`; Ok, Timeout, or Closed/Error.
  virtual io::IoResult read_batch(std::span<std::uint8_t> buf, int timeout_ms, std::vector<Chunk>& chunks);
  // Called about every 100 ms with the host time (heartbeats, reconnection).
  virtual void poll(std::int64_t /*now_ns*/) {}
  virtual std::string describe() const = 0;
};

// nullptr + *error for a file URL (files are replayed, not streamed) or a device that cannot open.
std::unique_ptr<ByteSource> open_stream(const io::DeviceUrl& url, std::string* error);

}  // namespace flydar::imu
