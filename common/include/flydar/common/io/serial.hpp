#pragma once
// Serial ports (termios, raw 8N1, any baud rate: standard ones through cfsetspeed, others such as
// 256000 through termios2/BOTHER) and pseudo-terminals (a simulated device's end).
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "flydar/common/io/fd.hpp"

namespace flydar::io {

class SerialPort {
 public:
  // Opens `path` raw at `baud` (ignored by pseudo-terminals). nullopt + error text on failure.
  static std::optional<SerialPort> open(const std::string& path, std::uint32_t baud, std::string* error = nullptr);

  IoResult read(std::span<std::uint8_t> buf, int timeout_ms) { return read_some(fd_.get(), buf, timeout_ms); }
  IoResult write(std::span<const std::uint8_t> data, int timeout_ms = 1000) {
    return write_all(fd_.get(), data, timeout_ms);
  }
  // Discards unread input and unsent output.
  void flush();
  int fd() const { return fd_.get(); }
  const std::string& path() const { return path_; }

 private:
  SerialPort(Fd fd, std::string path) : fd_(std::move(fd)), path_(std::move(path)) {}
  Fd fd_;
  std::string path_;
};

// Sets raw mode and a baud rate on an open terminal descriptor; false + error text on failure.
bool configure_serial(int fd, std::uint32_t baud, std::string* error);

// The device end of a pseudo-terminal: a simulator writes device bytes to master(); a client
// opens slave_path() as if it were /dev/ttyUSB0. Optionally keeps a symlink at a stable path
// pointing to the slave (so a reopened pty keeps its name).
class PseudoTerminal {
 public:
  static std::optional<PseudoTerminal> create(std::string* error = nullptr, const std::string& link_path = "");
  ~PseudoTerminal();
  PseudoTerminal(PseudoTerminal&&) noexcept = default;
  PseudoTerminal& operator=(PseudoTerminal&&) noexcept = default;

  int master() const { return master_.get(); }
  const std::string& slave_path() const { return slave_path_; }
  // The path a client should open: the symlink if one was asked for, else the slave.
  const std::string& device_path() const { return link_path_.empty() ? slave_path_ : link_path_; }
  IoResult read(std::span<std::uint8_t> buf, int timeout_ms) { return read_some(master_.get(), buf, timeout_ms); }
  IoResult write(std::span<const std::uint8_t> data, int timeout_ms = 1000) {
    return write_all(master_.get(), data, timeout_ms);
  }

 private:
  PseudoTerminal() = default;
  Fd master_;
  Fd keep_slave_;  // an open slave keeps the master from reporting EIO before the client connects
  std::string slave_path_;
  std::string link_path_;
};

}  // namespace flydar::io
