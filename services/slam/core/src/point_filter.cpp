#include "flydar/slam/point_filter.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <cstdint>
#include <limits>
#include <unordered_set>

namespace flydar::slam {

std::vector<std::size_t> voxel_filter_indices(const PointCloud& points, float voxel_m) {
  std::vector<std::size_t> out;
  out.reserve(points.size());
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(points.size() * 2);
  const float inv = 1.0f / voxel_m;
  // Cell indices beyond the int32 range (absurd coordinates) share the edge cells; non-finite
  // points are never kept (callers count them: prepare_scan).
  constexpr float kLimit = 2.1e9f;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2f& p = points[i];
    if (!p.allFinite()) continue;
    const auto ix = static_cast<std::int32_t>(std::clamp(std::floor(p.x() * inv), -kLimit, kLimit));
    const auto iy = static_cast<std::int32_t>(std::clamp(std::floor(p.y() * inv), -kLimit, kLimit));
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

PointCloud fill_surfaces(const PointCloud& ordered, float max_gap_m, float tolerance_m, float step_m) {
  PointCloud out;
  if (ordered.size() < 4 || step_m <= 0.0f) return out;
  // Beams between two returns that saw nothing (a doorway out of range) leave them consecutive:
  // only returns of neighbouring beams are joined, at most 1.5 times the median angle apart.
  const auto angle_between = [](const Eigen::Vector2f& u, const Eigen::Vector2f& v) {
    return std::abs(std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v)));
  };
  std::vector<float> angles;
  angles.reserve(ordered.size() - 1);
  for (std::size_t i = 0; i + 1 < ordered.size(); ++i) angles.push_back(angle_between(ordered[i], ordered[i + 1]));
  std::vector<float> sorted = angles;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const float max_angle = 1.5f * sorted[sorted.size() / 2];
  for (std::size_t i = 1; i + 2 < ordered.size(); ++i) {
    const Eigen::Vector2f &prev = ordered[i - 1], &a = ordered[i], &b = ordered[i + 1], &next = ordered[i + 2];
    if (angles[i] > max_angle) continue;
    const float gap = (b - a).norm();
    if (gap <= step_m || gap > max_gap_m || (a - prev).norm() > max_gap_m || (next - b).norm() > max_gap_m) continue;
    const Eigen::Vector2f u = (b - a) / gap;
    const Eigen::Vector2f n(-u.y(), u.x());
    if (std::abs(n.dot(prev - a)) > tolerance_m || std::abs(n.dot(next - a)) > tolerance_m) continue;
    if (u.dot(prev - a) >= 0.0f || u.dot(next - b) <= 0.0f) continue;
    for (float t = step_m; t < gap; t += step_m) out.push_back(a + t * u);
  }
  return out;
}

PointCloud drop_grazing(const PointCloud& ordered, float max_incidence_rad, float tolerance_m) {
  PointCloud out;
  out.reserve(ordered.size());
  const float min_cos = std::cos(max_incidence_rad);
  // Returns a, b, c (in beam order) on one line, seen at a slant from the sensor at `p` (one of them).
  const auto slanted = [&](const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c,
                           const Eigen::Vector2f& p) {
    const Eigen::Vector2f chord = c - a;
    const float length = chord.norm(), range = p.norm();
    if (length <= 0.0f || range <= 0.0f) return false;
    const Eigen::Vector2f n(-chord.y() / length, chord.x() / length);
    return std::abs(n.dot(b - a)) <= tolerance_m && (a - b).dot(c - b) < 0.0f && std::abs(n.dot(p)) < min_cos * range;
  };
  const std::size_t n = ordered.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2f& p = ordered[i];
    // On a slanted line with its neighbours on both sides, or with the two before or after it (the
    // end of a wall at a corner is a spot like the rest).
    const bool grazing = (i >= 1 && i + 1 < n && slanted(ordered[i - 1], p, ordered[i + 1], p)) ||
                         (i >= 2 && slanted(ordered[i - 2], ordered[i - 1], p, p)) ||
                         (i + 2 < n && slanted(p, ordered[i + 1], ordered[i + 2], p));
    if (!grazing) out.push_back(p);
  }
  return out;
}

namespace {

// The normal at `p` from its neighbours `near` (squared distance, index into `around`): the k
// nearest within the radius (ties by index), summed in index order so that the result does not
// depend on the order they were found in.
Eigen::Vector2f normal_from(const Eigen::Vector2f& p, const PointCloud& around,
                            std::vector<std::pair<float, std::size_t>>& near, float max_flatness) {
  if (near.size() < 3) return Eigen::Vector2f::Zero();
  std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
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
  if (larger <= 0.0 || smaller > static_cast<double>(max_flatness) * larger) return Eigen::Vector2f::Zero();
  // Eigenvector of the smaller eigenvalue: perpendicular to the principal direction.
  const double angle = 0.5 * std::atan2(2.0 * b, a - c);  // principal direction
  // Near the end of a line the motion along it is seen: such a point keeps its full gradient. A
  // point is inside its line when neighbours reach at least a third as far on either side.
  const Eigen::Vector2d tangent(std::cos(angle), std::sin(angle));
  double ahead = 0.0, behind = 0.0;
  for (const auto& [d2, j] : near) {
    const double t = tangent.dot((around[j] - p).cast<double>());
    ahead = std::max(ahead, t);
    behind = std::max(behind, -t);
  }
  if (std::min(ahead, behind) < std::max(ahead, behind) / 3.0) return Eigen::Vector2f::Zero();
  return {static_cast<float>(-std::sin(angle)), static_cast<float>(std::cos(angle))};
}

}  // namespace

PointCloud surface_normals_exhaustive(const PointCloud& at, const PointCloud& around, int k, float radius_m,
                                      float max_flatness) {
  PointCloud normals(at.size(), Eigen::Vector2f::Zero());
  if (!(radius_m > 0.0f)) return normals;
  const float r2 = radius_m * radius_m;
  const auto wanted = static_cast<std::size_t>(std::max(k, 3));
  std::vector<std::pair<float, std::size_t>> near;
  for (std::size_t i = 0; i < at.size(); ++i) {
    near.clear();
    for (std::size_t j = 0; j < around.size(); ++j) {
      const float d2 = (around[j] - at[i]).squaredNorm();
      if (d2 <= r2) near.emplace_back(d2, j);
    }
    if (near.size() > wanted) {
      std::nth_element(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(wanted), near.end());
      near.resize(wanted);
    }
    normals[i] = normal_from(at[i], around, near, max_flatness);
  }
  return normals;
}

PointCloud surface_normals(const PointCloud& at, const PointCloud& around, int k, float radius_m, float max_flatness) {
  PointCloud normals(at.size(), Eigen::Vector2f::Zero());
  if (at.empty() || around.empty() || !(radius_m > 0.0f)) return normals;
  // Bucket `around` into square cells a quarter of the radius wide (wider for a small radius over a
  // large extent: at most about 4 cells per point), then search rings of cells around each point
  // until the `k` nearest are surely inside the rings searched, or the rings cover the radius.
  // Non-finite points are never anyone's neighbour.
  Eigen::Vector2f lo(std::numeric_limits<float>::max(), std::numeric_limits<float>::max());
  Eigen::Vector2f hi = -lo;
  for (const auto& p : around) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (lo.x() > hi.x()) return normals;
  const double x0 = lo.x(), y0 = lo.y();
  const double extent = std::max(static_cast<double>(hi.x()) - x0, static_cast<double>(hi.y()) - y0);
  const double max_cells_per_side = std::max(1.0, std::floor(std::sqrt(4.0 * static_cast<double>(around.size()))));
  const double cell = std::max(0.25 * static_cast<double>(radius_m), extent / max_cells_per_side) * (1.0 + 1e-6);
  const int rings = static_cast<int>(std::ceil(static_cast<double>(radius_m) / cell));  // these cover the radius
  const auto cell_of = [&](const Eigen::Vector2f& p, int& cx, int& cy) {
    // Clamped before the conversion: anything that far out has no neighbours anyway.
    const double limit = max_cells_per_side + 4.0 * rings + 4.0;
    cx = static_cast<int>(std::clamp(std::floor((static_cast<double>(p.x()) - x0) / cell), -limit, limit));
    cy = static_cast<int>(std::clamp(std::floor((static_cast<double>(p.y()) - y0) / cell), -limit, limit));
  };
  int nx = 0, ny = 0;
  cell_of(hi, nx, ny);
  ++nx;
  ++ny;
  // Counting sort by cell (stable: each cell's points in index order).
  std::vector<std::uint32_t> start(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) + 1, 0);
  std::vector<std::int64_t> cell_index(around.size(), -1);
  for (std::size_t j = 0; j < around.size(); ++j) {
    if (!around[j].allFinite()) continue;
    int cx = 0, cy = 0;
    cell_of(around[j], cx, cy);  // within [0, nx) x [0, ny): lo <= p <= hi
    cell_index[j] = static_cast<std::int64_t>(cy) * nx + cx;
    ++start[static_cast<std::size_t>(cell_index[j]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> order(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t j = 0; j < around.size(); ++j)
    if (cell_index[j] >= 0) order[fill[static_cast<std::size_t>(cell_index[j])]++] = static_cast<std::uint32_t>(j);

  const float r2 = radius_m * radius_m;
  const auto wanted = static_cast<std::size_t>(std::max(k, 3));
  std::vector<std::pair<float, std::size_t>> near;
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (!at[i].allFinite()) continue;
    int cx = 0, cy = 0;
    cell_of(at[i], cx, cy);
    near.clear();
    for (int ring = 0; ring <= rings; ++ring) {
      for (int y = std::max(cy - ring, 0); y <= std::min(cy + ring, ny - 1); ++y) {
        const bool edge_row = y == cy - ring || y == cy + ring;
        for (int x = std::max(cx - ring, 0); x <= std::min(cx + ring, nx - 1); ++x) {
          if (!edge_row && x != cx - ring && x != cx + ring) continue;  // an inner ring's cell
          const std::size_t c = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x);
          for (std::uint32_t o = start[c]; o < start[c + 1]; ++o) {
            const std::size_t j = order[o];
            const std::pair<float, std::size_t> candidate{(around[j] - at[i]).squaredNorm(), j};
            if (candidate.first > r2) continue;
            // The k nearest so far, as a max-heap on (distance, index).
            if (near.size() < wanted) {
              near.push_back(candidate);
              std::push_heap(near.begin(), near.end());
            } else if (candidate < near.front()) {
              std::pop_heap(near.begin(), near.end());
              near.back() = candidate;
              std::push_heap(near.begin(), near.end());
            }
          }
        }
      }
      // Rings 0..ring hold every point within ring x cell of this one: done once the k-th
      // nearest so far is closer than that (with a margin for rounding).
      if (ring == 0 || near.size() < wanted) continue;
      const double reach = static_cast<double>(ring) * cell * (1.0 - 1e-5);
      if (static_cast<double>(near.front().first) < reach * reach) break;
    }
    normals[i] = normal_from(at[i], around, near, max_flatness);
  }
  return normals;
}

}  // namespace flydar::slam
