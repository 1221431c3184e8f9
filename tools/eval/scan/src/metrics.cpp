#include "flydar/eval_scan/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::eval_scan {

TruthIndex::TruthIndex(std::vector<TruthSample> samples) : samples_(std::move(samples)) {
  std::sort(samples_.begin(), samples_.end(), [](const auto& a, const auto& b) { return a.t_ns < b.t_ns; });
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    const TruthSample& a = samples_[i - 1];
    const TruthSample& b = samples_[i];
    const double step = wrap_pi(b.beam_heading_rad - a.beam_heading_rad);
    // Unwrapped, the heading goes from h_a to h_a + step; a crossing of 0 (mod 2 pi) lies between
    // when the wrapped heading jumps by about 2 pi.
    const double raw = b.beam_heading_rad - a.beam_heading_rad;
    if (std::abs(raw - step) < kPi) continue;  // no wrap between these samples
    const double to_north = step > 0 ? kTwoPi - a.beam_heading_rad : -a.beam_heading_rad;
    const double f = step != 0.0 ? to_north / step : 0.0;
    crossings_.push_back(a.t_ns + static_cast<std::int64_t>(std::llround(f * static_cast<double>(b.t_ns - a.t_ns))));
  }
}

const TruthSample* TruthIndex::nearest(std::int64_t t_ns, std::int64_t tolerance_ns) const {
  auto it = std::lower_bound(samples_.begin(), samples_.end(), t_ns,
                             [](const TruthSample& s, std::int64_t t) { return s.t_ns < t; });
  const TruthSample* best = nullptr;
  std::int64_t best_d = tolerance_ns + 1;
  for (auto c : {it, it == samples_.begin() ? it : it - 1}) {
    if (c == samples_.end()) continue;
    const std::int64_t d = std::abs(c->t_ns - t_ns);
    if (d < best_d) {
      best_d = d;
      best = &*c;
    }
  }
  return best;
}

std::optional<double> cut_error_s(const scan::Scan& scan, const std::vector<std::int64_t>& crossings) {
  auto it = std::lower_bound(crossings.begin(), crossings.end(), scan.cut_ns);
  std::optional<double> best;
  for (auto c : {it, it == crossings.begin() ? it : it - 1}) {
    if (c == crossings.end()) continue;
    const double e = ns_to_s(scan.cut_ns - *c);
    if (std::abs(e) < 0.1 && (!best || std::abs(e) < std::abs(*best))) best = e;
  }
  return best;
}

ScanErrors scan_errors(const scan::Scan& s, const TruthIndex& truth, const AxisAt& axis, const WallDistance& wall,
                       double declination) {
  ScanErrors e;
  double mid_x = 0, mid_y = 0;
  axis(s.start_ns + (s.end_ns - s.start_ns) / 2, mid_x, mid_y);
  const double c = std::cos(-declination), sn = std::sin(-declination);  // magnetic -> map rotation
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!(s.ranges_m[k] > 0.0f) || s.quality[k] == 0) continue;
    ++e.points;
    const std::int64_t t = s.start_ns + s_to_ns(static_cast<double>(s.time_offsets_s[k]));
    const TruthSample* ts = truth.nearest(t, 500'000);
    if (!ts) {
      ++e.unmatched;
      continue;
    }
    if (ts->floor_or_ceiling) {
      ++e.floor_or_ceiling;
      continue;
    }
    double ax = 0, ay = 0;
    axis(ts->t_ns, ax, ay);
    // The return at the scan's range along the true beam from the true origin, seen from the true
    // spin axis (magnetic frame). Using the scan's own range keeps a match to a neighbouring truth
    // sample (stamps are good to a fraction of the 62.5 us spacing) from pairing a return with a
    // truth dropout.
    const double beam_map = ts->beam_angle_rad - declination;
    const double r_scan = static_cast<double>(s.ranges_m[k]);
    const double px = ts->origin_x_m + r_scan * std::cos(beam_map) - ax;
    const double py = ts->origin_y_m + r_scan * std::sin(beam_map) - ay;
    const double true_angle = std::atan2(py, px) + declination;
    e.angle_error_rad.push_back(wrap_pi(static_cast<double>(s.angles_rad[k]) - true_angle));
    // The scan point in the map frame.
    const double r = static_cast<double>(s.ranges_m[k]);
    const double a = static_cast<double>(s.angles_rad[k]);
    const double mx = r * std::cos(a), my = r * std::sin(a);
    const double wx = c * mx - sn * my, wy = sn * mx + c * my;
    e.wall_distance_m.push_back(wall(mid_x + wx, mid_y + wy));
    e.wall_distance_point_time_m.push_back(wall(ax + wx, ay + wy));
  }
  return e;
}

std::vector<std::pair<double, double>> scan_points_in_map(const scan::Scan& s, double x, double y, double declination) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (!(s.ranges_m[k] > 0.0f) || s.quality[k] == 0) continue;
    const double a = static_cast<double>(s.angles_rad[k]) - declination;
    out.emplace_back(x + static_cast<double>(s.ranges_m[k]) * std::cos(a), y + static_cast<double>(s.ranges_m[k]) * std::sin(a));
  }
  return out;
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double percentile_of(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
  return v[i];
}

}  // namespace flydar::eval_scan
