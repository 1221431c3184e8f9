#pragma once
// A serial line's timing: bytes handed over at some instant leave the line at the baud rate
// (10 bit times per byte, 8N1). The link asks which bytes have left by a given instant.
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

namespace flydar::sim {

class BytePacer {
 public:
  // baud 0 = no limit (everything is due at its hand-over time). max_queue_bytes bounds the
  // backlog; bytes beyond it are dropped and counted (a real UART's FIFO overflows the same way).
  explicit BytePacer(std::uint32_t baud, std::size_t max_queue_bytes = 1 << 20);
  void push(std::int64_t t_ns, std::span<const std::uint8_t> bytes);
  // Moves every byte whose last bit has left by t_ns into `out`.
  void pop_due(std::int64_t t_ns, std::vector<std::uint8_t>& out);
  // Instant the next queued byte is due (INT64_MAX if none).
  std::int64_t next_due_ns() const;
  std::size_t queued() const { return queue_.size(); }
  std::uint64_t dropped() const { return dropped_; }
  double byte_time_ns() const { return byte_ns_; }

 private:
  struct Byte {
    std::int64_t due_ns;
    std::uint8_t value;
  };
  double byte_ns_;
  std::size_t max_queue_;
  std::deque<Byte> queue_;
  double line_free_ns_ = 0.0;  // instant the line finishes the last queued byte
  std::uint64_t dropped_ = 0;
};

}  // namespace flydar::sim
