#pragma once
// Non-blocking byte I/O on file descriptors with timeouts; the base of serial ports, pseudo-
// terminals and UDP sockets. Errors are results, never exceptions or crashes: a device that goes
// away reports IoStatus::Closed and can be reopened.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace flydar::io {

enum class IoStatus {
  Ok,        // bytes transferred (count > 0)
  Timeout,   // nothing within the timeout
  Closed,    // the peer or device went away (hang-up, EIO on a pty, read of 0 on a stream)
  Error      // another OS error (see message)
};

struct IoResult {
  IoStatus status = IoStatus::Ok;
  std::size_t count = 0;
  std::string message;
  bool ok() const { return status == IoStatus::Ok; }
};

// Owns a file descriptor (closed on destruction, movable).
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd();
  Fd(Fd&& o) noexcept : fd_(o.release()) {}
  Fd& operator=(Fd&& o) noexcept;
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release();
  void close();

 private:
  int fd_ = -1;
};

// Waits up to timeout_ms (-1 forever) for `fd` to become readable; then reads what is there.
IoResult read_some(int fd, std::span<std::uint8_t> buf, int timeout_ms);
// Writes all of `data`, waiting up to timeout_ms in total for the descriptor to accept it.
IoResult write_all(int fd, std::span<const std::uint8_t> data, int timeout_ms);
void set_nonblocking(int fd);
std::string errno_text(int err);

}  // namespace flydar::io
