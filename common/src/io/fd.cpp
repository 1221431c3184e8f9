#include "flydar/common/io/fd.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "flydar/common/time.hpp"

namespace flydar::io {

Fd::~Fd() { close(); }

Fd& Fd::operator=(Fd&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.release();
  }
  return *this;
}

int Fd::release() {
  const int f = fd_;
  fd_ = -1;
  return f;
}

void Fd::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

std::string errno_text(int err) { return std::strerror(err); }

void set_nonblocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

IoResult read_some(int fd, std::span<std::uint8_t> buf, int timeout_ms) {
  if (fd < 0) return {IoStatus::Closed, 0, "not open"};
  pollfd p{fd, POLLIN, 0};
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  if (r < 0) return {IoStatus::Error, 0, "poll: " + errno_text(errno)};
  if (r == 0) return {IoStatus::Timeout, 0, {}};
  if (p.revents & POLLNVAL) return {IoStatus::Closed, 0, "descriptor not open"};
  ssize_t n;
  do {
    n = ::read(fd, buf.data(), buf.size());
  } while (n < 0 && errno == EINTR);
  if (n > 0) return {IoStatus::Ok, static_cast<std::size_t>(n), {}};
  if (n == 0) return {IoStatus::Closed, 0, "end of stream"};
  if (errno == EAGAIN || errno == EWOULDBLOCK) return {IoStatus::Timeout, 0, {}};
  if (errno == EIO || errno == ENXIO || errno == ENODEV || errno == EBADF)
    return {IoStatus::Closed, 0, errno_text(errno)};
  return {IoStatus::Error, 0, "read: " + errno_text(errno)};
}

IoResult write_all(int fd, std::span<const std::uint8_t> data, int timeout_ms) {
  if (fd < 0) return {IoStatus::Closed, 0, "not open"};
  std::size_t done = 0;
  const std::int64_t deadline = monotonic_now_ns() + static_cast<std::int64_t>(timeout_ms) * kNsPerMs;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      const std::int64_t left_ms = (deadline - monotonic_now_ns()) / kNsPerMs;
      if (left_ms <= 0) return {IoStatus::Timeout, done, "write timed out"};
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, static_cast<int>(left_ms));
      if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) return {IoStatus::Closed, done, "peer hung up"};
      continue;
    }
    if (n < 0 && (errno == EIO || errno == EPIPE || errno == ENXIO || errno == ENODEV || errno == EBADF))
      return {IoStatus::Closed, done, errno_text(errno)};
    return {IoStatus::Error, done, "write: " + errno_text(errno)};
  }
  return {IoStatus::Ok, done, {}};
}

}  // namespace flydar::io
