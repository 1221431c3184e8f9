#include "flydar/sim/pacing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flydar::sim {

BytePacer::BytePacer(std::uint32_t baud, std::size_t max_queue_bytes)
    : byte_ns_(baud > 0 ? 10.0 * 1e9 / static_cast<double>(baud) : 0.0), max_queue_(max_queue_bytes) {}

void BytePacer::push(std::int64_t t_ns, std::span<const std::uint8_t> bytes) {
  double start = std::max(line_free_ns_, static_cast<double>(t_ns));
  for (std::uint8_t b : bytes) {
    if (queue_.size() >= max_queue_) {
      ++dropped_;
      continue;
    }
    start += byte_ns_;
    queue_.push_back({static_cast<std::int64_t>(std::ceil(start)), b});
  }
  line_free_ns_ = std::max(line_free_ns_, start);
}

void BytePacer::pop_due(std::int64_t t_ns, std::vector<std::uint8_t>& out) {
  while (!queue_.empty() && queue_.front().due_ns <= t_ns) {
    out.push_back(queue_.front().value);
    queue_.pop_front();
  }
}

std::int64_t BytePacer::next_due_ns() const {
  return queue_.empty() ? std::numeric_limits<std::int64_t>::max() : queue_.front().due_ns;
}

}  // namespace flydar::sim
