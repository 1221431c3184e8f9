#include "flydar/slam/point_filter.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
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

PointCloud surface_normals(const PointCloud& at, const PointCloud& around, int k, float radius_m, float max_flatness) {
  PointCloud normals(at.size(), Eigen::Vector2f::Zero());
  const float r2 = radius_m * radius_m;
  const auto wanted = static_cast<std::size_t>(std::max(k, 3));
  std::vector<std::pair<float, std::size_t>> near;
  for (std::size_t i = 0; i < at.size(); ++i) {
    near.clear();
    for (std::size_t j = 0; j < around.size(); ++j) {
      const float d2 = (around[j] - at[i]).squaredNorm();
      if (d2 <= r2) near.emplace_back(d2, j);
    }
    if (near.size() < 3) continue;
    if (near.size() > wanted) {
      std::nth_element(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(wanted), near.end());
      near.resize(wanted);
    }
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& [d2, j] : near) mean += around[j].cast<double>();
    mean /= static_cast<double>(near.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& [d2, j] : near) {
      const Eigen::Vector2d d = around[j].cast<double>() - mean;
      cov += d * d.transpose();
    }
    // Closed-form eigen decomposition of the symmetric 2x2 covariance.
    const double a = cov(0, 0), b = cov(0, 1), c = cov(1, 1);
    const double half_trace = 0.5 * (a + c), root = std::hypot(0.5 * (a - c), b);
    const double larger = half_trace + root, smaller = half_trace - root;
    if (larger <= 0.0 || smaller > static_cast<double>(max_flatness) * larger) continue;
    // Eigenvector of the smaller eigenvalue: perpendicular to the principal direction.
    const double angle = 0.5 * std::atan2(2.0 * b, a - c);  // principal direction
    // Near the end of a line the motion along it is seen: such a point keeps its full gradient. A
    // point is inside its line when neighbours reach at least a third as far on either side.
    const Eigen::Vector2d tangent(std::cos(angle), std::sin(angle));
    double ahead = 0.0, behind = 0.0;
    for (const auto& [d2, j] : near) {
      const double t = tangent.dot((around[j] - at[i]).cast<double>());
      ahead = std::max(ahead, t);
      behind = std::max(behind, -t);
    }
    if (std::min(ahead, behind) < std::max(ahead, behind) / 3.0) continue;
    normals[i] = Eigen::Vector2f(static_cast<float>(-std::sin(angle)), static_cast<float>(std::cos(angle)));
  }
  return normals;
}

}  // namespace flydar::slam
