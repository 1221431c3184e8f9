#pragma once
// Point-cloud reduction before matching: a voxel filter (one point per occupied square cell, the
// first one seen) and the adaptive voxel filter of Hess et al. (ICRA 2016; Cartographer's
// adaptive_voxel_filter): the largest voxel edge, found by bisection, that still leaves at least
// `min_points` points. Both are deterministic and keep the input order; non-finite points are
// never kept (the adaptive filter returns its input unchanged when it has `min_points` or fewer).
#include <cstddef>
#include <vector>

#include "flydar/slam/scan.hpp"

namespace flydar::slam {

PointCloud voxel_filter(const PointCloud& points, float voxel_m);
// The indices (ascending) of the points voxel_filter keeps, to filter data attached to the points.
std::vector<std::size_t> voxel_filter_indices(const PointCloud& points, float voxel_m);
PointCloud adaptive_voxel_filter(const PointCloud& points, int min_points, float max_voxel_m);

// Points every `step_m` on the segment between consecutive returns of a scan (in beam order) that
// lie on one straight surface: at most `max_gap_m` apart, and the returns before and after them
// continue the line (within `tolerance_m` of it, outwards), and seen by neighbouring beams (at most
// 1.5 times the median angle between consecutive returns apart). A wall seen at a slant is hit in spots
// spaced like the beams; these points hold the wall between them. Only the points in between.
PointCloud fill_surfaces(const PointCloud& ordered, float max_gap_m, float tolerance_m, float step_m);

// The returns of a scan (in beam order) without those that see a straight surface at a grazing
// angle: a return on one line (within `tolerance_m`) with its neighbours on both sides, or with the
// two before or after it, where that line is seen at more than `max_incidence_rad` from its
// normal. Such a wall is hit in spots the beams' pattern places.
PointCloud drop_grazing(const PointCloud& ordered, float max_incidence_rad, float tolerance_m);

// The unit surface normal at each point of `at`, from the `k` nearest points of `around` within
// `radius_m` (principal components): zero where fewer than 3 are found or where they do not lie
// along a line (smaller over larger covariance eigenvalue above `max_flatness`), and zero near a
// line's end (neighbours reach less than a third as far on one side as on the other), where the
// motion along the line is seen. The sign is arbitrary.
// The neighbours come from a bucket grid (cells a quarter of `radius_m`, searched in rings until
// the k nearest are surely found); ties in distance go to the lower index, and the result is
// identical to surface_normals_exhaustive(), which compares every pair (the reference).
PointCloud surface_normals(const PointCloud& at, const PointCloud& around, int k, float radius_m, float max_flatness);
PointCloud surface_normals_exhaustive(const PointCloud& at, const PointCloud& around, int k, float radius_m,
                                      float max_flatness);

}  // namespace flydar::slam
