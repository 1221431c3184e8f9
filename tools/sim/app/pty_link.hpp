#pragma once
// A simulated device's serial line on a pseudo-terminal: bytes handed over at an instant leave
// at the baud rate (BytePacer), the host's bytes are read back, and the line can be unplugged
// (the pty closes: the client sees a hang-up) and plugged in again (a new pty; the optional
// symlink follows it). In fast mode bytes are written at once, waiting for the reader.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "flydar/common/io/serial.hpp"
#include "flydar/sim/pacing.hpp"

namespace flydar::sim::app {

class PtyLink {
 public:
  PtyLink(std::string name, std::string link_path, std::uint32_t baud, bool fast);
  // Creates the pty; false and a reason on failure.
  bool open(std::string* error);
  void unplug();
  bool is_open() const { return pty_.has_value(); }
  std::string device_path() const { return pty_ ? pty_->device_path() : ""; }
  std::string slave_path() const { return pty_ ? pty_->slave_path() : ""; }

  void push(std::int64_t t_ns, std::span<const std::uint8_t> bytes);
  // Writes every byte due by now_ns.
  void service(std::int64_t now_ns);
  // Bytes the host wrote (empty if none or unplugged).
  std::vector<std::uint8_t> read();

  std::uint64_t bytes_written() const { return written_; }
  std::uint64_t bytes_dropped() const { return dropped_ + pacer_.dropped(); }

 private:
  void write(std::span<const std::uint8_t> bytes);
  std::string name_;
  std::string link_path_;
  bool fast_;
  std::optional<io::PseudoTerminal> pty_;
  BytePacer pacer_;
  std::uint64_t written_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace flydar::sim::app
