#include "flydar/scan_assembler/scan_geometry.hpp"

#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

namespace flydar::scan {

Scan make_scan(const Revolution& rev, const AssemblerConfig& c, GeometryCounts* counts) {
  Scan scan;
  const std::size_t n = rev.samples.size();
  scan.angle_mode = c.angle_mode;
  scan.cut_ns = rev.cut_ns;
  scan.end_cut_ns = rev.end_cut_ns;
  scan.revolution = rev.number;
  scan.direction = rev.direction;
  scan.range_min_m = c.range_min_m;
  scan.range_max_m = c.range_max_m;
  if (n == 0) return scan;
  scan.start_ns = rev.samples.front().t_ns;
  scan.end_ns = rev.samples.back().t_ns;
  double rate_sum = 0.0;
  for (const HeadedSample& s : rev.samples) rate_sum += s.rate_rad_s;
  scan.mean_rate_rad_s = rate_sum / static_cast<double>(n);
  scan.angular_resolution_rad = kTwoPi / static_cast<double>(n);
  scan.angles_rad.resize(n);
  scan.ranges_m.resize(n);
  scan.time_offsets_s.resize(n);
  scan.quality.resize(n);

  const bool offset = c.mount_x_m != 0.0 || c.mount_y_m != 0.0;
  GeometryCounts local;
  for (std::size_t j = 0; j < n; ++j) {
    const HeadedSample& s = rev.samples[j];
    const double psi_beam = c.angle_mode == AngleMode::PerSample
                                ? s.heading_rad
                                : rev.cut_heading_rad + scan.mean_rate_rad_s * ns_to_s(s.t_ns - rev.cut_ns);
    const double alpha_beam = kPi / 2.0 - psi_beam;
    scan.time_offsets_s[j] = static_cast<float>(ns_to_s(s.t_ns - scan.start_ns));
    const float r = s.range_m;
    const bool returned = r > 0.0f && s.quality > 0;
    const bool in_range = std::isfinite(r) && r >= c.range_min_m && r <= c.range_max_m;
    if (!returned || !in_range) {
      ++(returned ? local.out_of_range : local.no_return);
      scan.angles_rad[j] = static_cast<float>(wrap_pi(alpha_beam));
      scan.ranges_m[j] = 0.0f;
      scan.quality[j] = 0;
      continue;
    }
    ++local.points;
    scan.quality[j] = s.quality;
    if (!offset) {
      scan.angles_rad[j] = static_cast<float>(wrap_pi(alpha_beam));
      scan.ranges_m[j] = r;
      continue;
    }
    const double alpha_body = alpha_beam + c.mount_yaw_rad;
    const double ca = std::cos(alpha_body), sa = std::sin(alpha_body);
    // Body +x points at alpha_body, body +y (right, FRD) at alpha_body - pi/2.
    const double px = c.mount_x_m * ca + c.mount_y_m * sa + static_cast<double>(r) * std::cos(alpha_beam);
    const double py = c.mount_x_m * sa - c.mount_y_m * ca + static_cast<double>(r) * std::sin(alpha_beam);
    scan.angles_rad[j] = static_cast<float>(std::atan2(py, px));
    scan.ranges_m[j] = static_cast<float>(std::hypot(px, py));
  }
  if (counts) {
    counts->points += local.points;
    counts->no_return += local.no_return;
    counts->out_of_range += local.out_of_range;
  }
  return scan;
}

}  // namespace flydar::scan
