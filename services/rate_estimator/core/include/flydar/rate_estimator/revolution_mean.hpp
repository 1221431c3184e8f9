#pragma once
// The mean of a spinning magnetometer's horizontal axes over exactly the last revolution.
//
// A spinning body's magnetometer axis is a sinusoid about its hard-iron offset. An exponential
// running mean leaves a ripple at the spin frequency (amplitude / (2 pi f tau): 1.6 % at 5 Hz and
// tau = 2 s) and, started at rest, carries the static reading's offset for seconds into the spin.
// The mean over one whole period of a sinusoid is its offset exactly, whatever its phase: here it
// is the integral of the piecewise-linear signal over the last 2 pi / |rate| seconds (at most
// max_window_s) divided by that window, from running trapezoid integrals kept in a ring.
#include <array>
#include <cstdint>

namespace flydar::rate {

class RevolutionMean {
 public:
  explicit RevolutionMean(double max_window_s = 2.0) : max_window_s_(max_window_s) {}

  void reset() { count_ = 0; }
  // One sample (time strictly increasing; a sample not after the previous one is ignored).
  void add(std::int64_t t_ns, double x, double y);
  // The mean over the last revolution at rate_rad_s (a window of max_window_s when the rate is
  // slower than that, or over everything so far when less has been seen). False before a sample.
  bool mean(double rate_rad_s, double& x, double& y) const;

 private:
  struct Entry {
    std::int64_t t_ns;
    double x, y;    // the sample
    double ix, iy;  // integral of the signal from the first sample to t_ns (trapezoid), gauss·s
  };
  static constexpr int kCapacity = 1024;  // 2 s at 500 Hz; older entries are overwritten
  const Entry& at(int k) const { return ring_[static_cast<std::size_t>((head_ - k + kCapacity) % kCapacity)]; }

  double max_window_s_;
  std::array<Entry, kCapacity> ring_{};
  int head_ = -1;   // index of the newest entry
  int count_ = 0;   // entries held (<= kCapacity)
};

}  // namespace flydar::rate
