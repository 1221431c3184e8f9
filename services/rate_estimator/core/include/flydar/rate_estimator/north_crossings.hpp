#pragma once
// Counts magnetic-north crossings of a heading sampled at a tick rate (a step of more than half a
// turn between two ticks means the heading wrapped through 0 = north).
#include <cmath>
#include <cstdint>
#include <numbers>

namespace flydar::rate {

class NorthCrossings {
 public:
  // heading in [0, 2 pi); returns the count so far.
  std::uint32_t update(double heading_rad) {
    if (have_ && std::abs(heading_rad - last_) > std::numbers::pi) ++count_;
    last_ = heading_rad;
    have_ = true;
    return count_;
  }
  void reset() {
    have_ = false;
    count_ = 0;
  }
  std::uint32_t count() const { return count_; }

 private:
  bool have_ = false;
  double last_ = 0;
  std::uint32_t count_ = 0;
};

}  // namespace flydar::rate
