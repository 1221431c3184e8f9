#include "flydar/laser_gateway/testing/simulated_link.hpp"

#include <algorithm>
#include <cmath>

namespace flydar::laser::testing {

SimulatedLink::SimulatedLink(FakeRplidar& device, std::uint32_t baud, double sample_rate_hz)
    : device_(device), byte_ns_(10.0 * 1e9 / baud), sample_ns_(1e9 / sample_rate_hz) {}

void SimulatedLink::queue(const std::vector<std::uint8_t>& bytes, std::int64_t ready_ns) {
  double t = static_cast<double>(std::max(ready_ns, line_free_ns_));
  for (std::uint8_t b : bytes) {
    t += byte_ns_;
    if (connected_) in_flight_.emplace_back(static_cast<std::int64_t>(t), b);
  }
  line_free_ns_ = static_cast<std::int64_t>(t);
}

void SimulatedLink::host_send(std::span<const std::uint8_t> bytes, std::int64_t now_ns) {
  if (!connected_ || bytes.empty()) return;
  device_.receive(bytes);
  if (device_.scanning() && (!was_scanning_ || device_.next_index() == 0)) {
    stream_start_ns_ = now_ns;
    frames_ = 0;
  }
  was_scanning_ = device_.scanning();
  queue(device_.take_tx(), now_ns);  // responses and a stream descriptor
}

std::int64_t SimulatedLink::sample_time_ns(std::uint64_t index) const {
  return stream_start_ns_ + static_cast<std::int64_t>(std::llround(static_cast<double>(index + 1) * sample_ns_));
}

std::vector<std::uint8_t> SimulatedLink::advance(std::int64_t now_ns) {
  if (device_.scanning()) {
    const std::size_t spf = samples_per_frame(*device_.format());
    // Queue every frame whose last sample has been measured by now (an ultra capsule also waits
    // for the next capsule's first sample: its last prediction refers to it).
    const std::uint64_t wait = *device_.format() == FrameFormat::CapsuleUltra ? spf : spf - 1;
    while (sample_time_ns(device_.next_index() + wait) <= now_ns) {
      const std::int64_t complete = sample_time_ns(device_.next_index() + wait);
      device_.stream_frames(1);
      auto bytes = device_.take_tx();
      if (tamper) tamper(frames_, bytes);
      ++frames_;
      queue(bytes, complete);
    }
  }
  std::vector<std::uint8_t> out;
  while (!in_flight_.empty() && in_flight_.front().first <= now_ns) {
    out.push_back(in_flight_.front().second);
    in_flight_.pop_front();
  }
  return out;
}

}  // namespace flydar::laser::testing
