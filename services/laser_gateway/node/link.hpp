#pragma once
// The gateway's serial link: opens the device (a serial port or a pseudo-terminal, usually by a
// stable path or symlink), moves bytes between it and the LaserGateway core, and reopens it when
// it disappears (read error or hang-up, e.g. a USB unplug or a simulator restart) or when the core
// asks for a reconnect (device silent). Host time comes from flydar::host_now_ns(). No DDS.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "flydar/common/io/serial.hpp"
#include "flydar/laser_gateway/gateway.hpp"

namespace flydar::laser {

class GatewayLink {
 public:
  // read_pause_s: after a read, let this much data accumulate before the next one (fewer wake-ups;
  // sample times do not depend on it, they come from the sample index).
  GatewayLink(LaserGateway& gateway, std::string path, std::uint32_t baud, double reconnect_interval_s,
              double read_pause_s = 0.001);

  // One turn: (re)opens the device if due, sends what the core asks, waits up to wait_ms for
  // bytes, hands them to the core with their arrival time, advances the core's timers.
  void step(int wait_ms);
  // Sends STOP if the device is open (shutdown).
  void close();

  bool is_open() const { return port_.has_value(); }
  std::uint64_t opens() const { return opens_; }          // successful opens
  std::uint64_t link_losses() const { return losses_; }   // device vanished or was closed for a reconnect
  // Human-readable link events since the last call (for the log).
  std::vector<std::string> take_messages();

 private:
  void try_open(std::int64_t now_ns);
  void lose(std::int64_t now_ns, const std::string& why);

  LaserGateway& gateway_;
  std::string path_;
  std::uint32_t baud_;
  std::int64_t reconnect_interval_ns_;
  std::int64_t read_pause_ns_;
  std::optional<io::SerialPort> port_;
  std::int64_t next_attempt_ns_ = 0;
  std::string last_open_error_;
  std::uint64_t opens_ = 0;
  std::uint64_t losses_ = 0;
  std::vector<std::uint8_t> buf_;
  std::vector<std::string> messages_;
};

}  // namespace flydar::laser
