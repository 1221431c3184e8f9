#pragma once
// Test support: a FakeRplidar behind a serial link of a given baud rate, in simulated time. The
// device measures samples at `sample_rate_hz` from the moment it receives a scan request; a frame
// is queued when its last sample has been measured, and its bytes reach the host one by one at 10
// bits per byte (8N1). Responses are queued when the request arrives.
#include <cstdint>
#include <deque>
#include <functional>
#include <span>
#include <vector>

#include "flydar/laser_gateway/testing/fake_rplidar.hpp"

namespace flydar::laser::testing {

class SimulatedLink {
 public:
  SimulatedLink(FakeRplidar& device, std::uint32_t baud = 256000, double sample_rate_hz = 16000.0);

  // Host -> device at now_ns (delivered at once; a request's answer starts then).
  void host_send(std::span<const std::uint8_t> bytes, std::int64_t now_ns);
  // Bytes whose last bit reached the host by now_ns.
  std::vector<std::uint8_t> advance(std::int64_t now_ns);
  // While disconnected, bytes are lost both ways (the device keeps measuring).
  void set_connected(bool connected) { connected_ = connected; }
  // True instant of device sample `index` of the current stream.
  std::int64_t sample_time_ns(std::uint64_t index) const;
  std::int64_t stream_start_ns() const { return stream_start_ns_; }
  // Applied to each measurement frame's bytes before they go on the line (frame count since the
  // stream started): drop, insert or flip bytes to model a bad link.
  std::function<void(std::uint64_t frame, std::vector<std::uint8_t>& bytes)> tamper;

 private:
  void queue(const std::vector<std::uint8_t>& bytes, std::int64_t ready_ns);

  FakeRplidar& device_;
  double byte_ns_;
  double sample_ns_;
  bool connected_ = true;
  bool was_scanning_ = false;
  std::int64_t stream_start_ns_ = 0;
  std::int64_t line_free_ns_ = 0;
  std::uint64_t frames_ = 0;
  std::deque<std::pair<std::int64_t, std::uint8_t>> in_flight_;  // (arrival, byte)
};

}  // namespace flydar::laser::testing
