#include "flydar/slam/scan_preparation.hpp"

#include <algorithm>
#include <cmath>

#include "flydar/slam/point_filter.hpp"

namespace flydar::slam {

PreparedScan prepare_scan(const Scan& scan, const SlamConfig& config) {
  PreparedScan out;
  const std::size_t n = std::min(scan.ranges_m.size(), scan.angles_rad.size());
  const double near = std::max(config.hit_range_min_m, static_cast<double>(scan.range_min_m));
  const double sensor_max = std::isfinite(scan.range_max_m) ? static_cast<double>(scan.range_max_m) : 1e9;
  const bool timed = scan.time_offsets_s.size() == n && n > 0;
  PointCloud returns, misses;
  std::vector<float> return_times, miss_times;
  returns.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = scan.ranges_m[i], a = scan.angles_rad[i];
    if (!std::isfinite(a) || std::isnan(r)) {
      ++out.non_finite;
      continue;
    }
    const float t = timed ? scan.time_offsets_s[i] : 0.0f;
    if (!std::isfinite(t) || std::abs(static_cast<double>(t)) > config.scan_time_offset_max_s) {
      ++out.bad_time;
      continue;
    }
    const Eigen::Vector2f dir(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
    if (r >= sensor_max || std::isinf(r)) {
      ++out.no_return;
      if (config.free_ray_length_m > 0.0) {
        misses.push_back(dir * static_cast<float>(config.free_ray_length_m));
        miss_times.push_back(t);
      }
      continue;
    }
    if (r < near) {
      ++out.too_near;
      continue;
    }
    if (r > config.hit_range_max_m) {
      ++out.too_far;
      if (config.free_ray_length_m > 0.0) {
        misses.push_back(dir * static_cast<float>(config.free_ray_length_m));
        miss_times.push_back(t);
      }
      continue;
    }
    returns.push_back(dir * static_cast<float>(r));
    return_times.push_back(t);
    out.max_return_range_m = std::max(out.max_return_range_m, r);
  }
  // The voxel filter keeps the first point of each cell; its time goes with it.
  const auto filtered = [&](const PointCloud& points, const std::vector<float>& times, PointCloud& kept,
                            std::vector<float>& kept_times) {
    for (const std::size_t i : voxel_filter_indices(points, static_cast<float>(config.voxel_m))) {
      kept.push_back(points[i]);
      if (timed) kept_times.push_back(times[i]);
    }
  };
  filtered(returns, return_times, out.data.returns, out.data.return_times_s);
  filtered(misses, miss_times, out.data.misses, out.data.miss_times_s);
  return out;
}

}  // namespace flydar::slam
