#include "flydar/rate_estimator/revolution_mean.hpp"

#include <algorithm>
#include <cmath>

#include "flydar/common/frames.hpp"

namespace flydar::rate {

void RevolutionMean::add(std::int64_t t_ns, double x, double y) {
  Entry e{t_ns, x, y, 0.0, 0.0};
  if (count_ > 0) {
    const Entry& last = at(0);
    if (t_ns <= last.t_ns) return;
    const double dt = static_cast<double>(t_ns - last.t_ns) * 1e-9;
    e.ix = last.ix + 0.5 * (last.x + x) * dt;
    e.iy = last.iy + 0.5 * (last.y + y) * dt;
  }
  head_ = (head_ + 1) % kCapacity;
  ring_[static_cast<std::size_t>(head_)] = e;
  count_ = std::min(count_ + 1, kCapacity);
}

bool RevolutionMean::mean(double rate_rad_s, double& x, double& y) const {
  if (count_ == 0) return false;
  const Entry& newest = at(0);
  const Entry& oldest = at(count_ - 1);
  const double held_s = static_cast<double>(newest.t_ns - oldest.t_ns) * 1e-9;
  const double spin = std::abs(rate_rad_s);
  double window_s = spin > 0 ? 2.0 * kPi / spin : max_window_s_;
  window_s = std::min(window_s, max_window_s_);
  if (held_s <= 0) {
    x = newest.x;
    y = newest.y;
    return true;
  }
  if (window_s >= held_s) {
    x = (newest.ix - oldest.ix) / held_s;
    y = (newest.iy - oldest.iy) / held_s;
    return true;
  }
  // The window's start lies between two held entries: binary search on age k (entries k and k+1
  // bracket it), then the integral there by the trapezoid of the linear signal up to the start.
  const std::int64_t start_ns = newest.t_ns - static_cast<std::int64_t>(window_s * 1e9);
  int lo = 0, hi = count_ - 1;  // at(lo).t > start >= at(hi).t
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (at(mid).t_ns > start_ns) lo = mid; else hi = mid;
  }
  const Entry& a = at(hi);  // older
  const Entry& b = at(lo);  // newer
  const double span = static_cast<double>(b.t_ns - a.t_ns) * 1e-9;
  const double s = static_cast<double>(start_ns - a.t_ns) * 1e-9;
  const double f = span > 0 ? s / span : 0.0;
  const double xs = a.x + f * (b.x - a.x), ys = a.y + f * (b.y - a.y);
  const double ix = a.ix + 0.5 * (a.x + xs) * s, iy = a.iy + 0.5 * (a.y + ys) * s;
  const double w = static_cast<double>(newest.t_ns - start_ns) * 1e-9;
  x = (newest.ix - ix) / w;
  y = (newest.iy - iy) / w;
  return true;
}

}  // namespace flydar::rate
