#pragma once
// Batched UDP receive for the IMU gateway: one wake-up takes every datagram already queued on
// the socket (an autopilot sends one MAVLink datagram per message, 1,000+ per second), each with
// the kernel's receive time (SO_TIMESTAMPNS) converted to host time, so reading late in a batch
// does not shift arrival times and the clock mapper's lower envelope stays sharp.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "flydar/common/io/fd.hpp"

namespace flydar::imu {

// One datagram inside the buffer given to receive_batch().
struct Chunk {
  std::size_t offset = 0;
  std::size_t size = 0;
  std::int64_t arrival_ns = 0;  // host time (flydar::host_now_ns clock) the kernel received it
  bool kernel_time = false;     // false: arrival_ns is the read time (no usable kernel stamp)
};

// Asks the kernel to stamp received datagrams on `fd` (SO_TIMESTAMPNS). False if it refuses
// (receive_batch then stamps with the read time). Linux turns receive stamping on through a deferred
// work item: datagrams that arrive in the first moments after the first socket of the host asks
// for it are stamped at recvmsg (a stamp later than the read began) and get the read time here.
bool enable_receive_timestamps(int fd);

// Waits up to timeout_ms for `fd` to become readable, then takes queued datagrams without waiting
// again, while at least one largest datagram (64 KiB) still fits in `buf` and at most
// `max_datagrams`. Appends one Chunk per datagram. Ok with count = datagrams taken, Timeout, or
// Error. ICMP "port unreachable" from a connected peer is not an error (the peer is not up yet).
io::IoResult receive_batch(int fd, std::span<std::uint8_t> buf, int timeout_ms, std::vector<Chunk>& chunks,
                           std::size_t max_datagrams = 512);

}  // namespace flydar::imu
