#pragma once
// Point-cloud reduction before matching: a voxel filter (one point per occupied square cell, the
// first one seen) and the adaptive voxel filter of Hess et al. (ICRA 2016; Cartographer's
// adaptive_voxel_filter): the largest voxel edge, found by bisection, that still leaves at least
// `min_points` points. Both are deterministic and keep the input order.
#include <cstddef>
#include <vector>

#include "flydar/slam/scan.hpp"

namespace flydar::slam {

PointCloud voxel_filter(const PointCloud& points, float voxel_m);
// The indices (ascending) of the points voxel_filter keeps, to filter data attached to the points.
std::vector<std::size_t> voxel_filter_indices(const PointCloud& points, float voxel_m);
PointCloud adaptive_voxel_filter(const PointCloud& points, int min_points, float max_voxel_m);

}  // namespace flydar::slam
