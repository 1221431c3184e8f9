#include "udp_batch.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "flydar/common/time.hpp"

namespace flydar::imu {
namespace {
constexpr std::size_t kMaxDatagram = 65536;

std::int64_t realtime_now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSec + ts.tv_nsec;
}
}  // namespace

bool enable_receive_timestamps(int fd) {
  const int one = 1;
  return ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) == 0;
}

io::IoResult receive_batch(int fd, std::span<std::uint8_t> buf, int timeout_ms, std::vector<Chunk>& chunks,
                           std::size_t max_datagrams) {
  pollfd p{fd, POLLIN, 0};
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  if (r < 0) return {io::IoStatus::Error, 0, "poll: " + io::errno_text(errno)};
  if (r == 0) return {io::IoStatus::Timeout, 0, {}};

  // Kernel stamps are CLOCK_REALTIME; host time is monotonic-based: map through the age.
  const std::int64_t host_now = host_now_ns();
  const std::int64_t real_now = realtime_now_ns();
  std::size_t used = 0, taken = 0;
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  while (taken < max_datagrams && buf.size() - used >= std::min(kMaxDatagram, buf.size())) {
    iovec iov{buf.data() + used, buf.size() - used};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd, &msg, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR || errno == ECONNREFUSED) break;
      if (taken > 0) break;  // report what arrived; the error shows again on the next call
      return {io::IoStatus::Error, 0, "recvmsg: " + io::errno_text(errno)};
    }
    std::int64_t arrival = host_now;
    bool kernel_time = false;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        const std::int64_t age = real_now - (static_cast<std::int64_t>(ts.tv_sec) * kNsPerSec + ts.tv_nsec);
        // A wall-clock step between the kernel's stamp and now would give a nonsense age; so does
        // a stamp the kernel made in this recvmsg (stamping not yet live: negative age).
        if (age >= 0 && age < kNsPerSec) {
          arrival = host_now - age;
          kernel_time = true;
        }
      }
    }
    chunks.push_back({used, static_cast<std::size_t>(n), arrival, kernel_time});
    used += static_cast<std::size_t>(n);
    ++taken;
  }
  if (taken == 0) return {io::IoStatus::Timeout, 0, {}};
  return {io::IoStatus::Ok, taken, {}};
}

}  // namespace flydar::imu
