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
  PointCloud returns, misses;
  returns.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = scan.ranges_m[i], a = scan.angles_rad[i];
    if (!std::isfinite(a) || std::isnan(r)) {
      ++out.non_finite;
      continue;
    }
    const Eigen::Vector2f dir(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)));
    if (r >= sensor_max || std::isinf(r)) {
      ++out.no_return;
      if (config.free_ray_length_m > 0.0) misses.push_back(dir * static_cast<float>(config.free_ray_length_m));
      continue;
    }
    if (r < near) {
      ++out.too_near;
      continue;
    }
    if (r > config.hit_range_max_m) {
      ++out.too_far;
      if (config.free_ray_length_m > 0.0) misses.push_back(dir * static_cast<float>(config.free_ray_length_m));
      continue;
    }
    returns.push_back(dir * static_cast<float>(r));
    out.max_return_range_m = std::max(out.max_return_range_m, r);
  }
  out.data.returns = voxel_filter(returns, static_cast<float>(config.voxel_m));
  out.data.misses = voxel_filter(misses, static_cast<float>(config.voxel_m));
  return out;
}

}  // namespace flydar::slam
