#include "flydar/slam/point_filter.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace flydar::slam {

std::vector<std::size_t> voxel_filter_indices(const PointCloud& points, float voxel_m) {
  std::vector<std::size_t> out;
  out.reserve(points.size());
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(points.size() * 2);
  const float inv = 1.0f / voxel_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2f& p = points[i];
    const auto ix = static_cast<std::int32_t>(std::floor(p.x() * inv));
    const auto iy = static_cast<std::int32_t>(std::floor(p.y() * inv));
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
                              static_cast<std::uint32_t>(iy);
    if (seen.insert(key).second) out.push_back(i);
  }
  return out;
}

PointCloud voxel_filter(const PointCloud& points, float voxel_m) {
  PointCloud out;
  const std::vector<std::size_t> kept = voxel_filter_indices(points, voxel_m);
  out.reserve(kept.size());
  for (const std::size_t i : kept) out.push_back(points[i]);
  return out;
}

PointCloud adaptive_voxel_filter(const PointCloud& points, int min_points, float max_voxel_m) {
  const auto wanted = static_cast<std::size_t>(min_points);
  if (points.size() <= wanted) return points;
  PointCloud result = voxel_filter(points, max_voxel_m);
  if (result.size() >= wanted) return result;
  // Bisect the voxel edge: `high` leaves too few points, `low` enough.
  float low = max_voxel_m / 2.0f, high = max_voxel_m;
  result = voxel_filter(points, low);
  while (result.size() < wanted && low > 1e-3f) {
    high = low;
    low /= 2.0f;
    result = voxel_filter(points, low);
  }
  for (int i = 0; i < 6 && high - low > 1e-3f * low; ++i) {
    const float mid = 0.5f * (low + high);
    PointCloud candidate = voxel_filter(points, mid);
    if (candidate.size() >= wanted) {
      low = mid;
      result.swap(candidate);
    } else {
      high = mid;
    }
  }
  return result;
}

}  // namespace flydar::slam
