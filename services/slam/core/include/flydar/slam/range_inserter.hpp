#pragma once
// Inserts one scan into a probability grid: every cell holding a return gets one "hit" update,
// every other cell a ray crosses from the sensor to a return (or along a no-return ray cut to the
// free-space length) one "miss" update; each cell is updated at most once per scan (update
// markers, as in Hess et al., ICRA 2016, section IV). Rays are traced exactly through the cells
// they cross (Amanatides and Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing", 1987).
#include <cstdint>
#include <vector>

#include "flydar/slam/grid.hpp"
#include "flydar/slam/scan.hpp"

namespace flydar::slam {

class RangeInserter {
 public:
  RangeInserter(float hit_probability, float miss_probability);
  // `origin` and the points are in the grid's frame (m). `surface`: points on the surface between
  // returns (fill_surfaces), updated as hits but casting no ray.
  void insert(const Eigen::Vector2f& origin, const PointCloud& returns, const PointCloud& misses,
              ProbabilityGrid& grid, const PointCloud& surface = {}) const;

 private:
  std::vector<std::uint16_t> hit_table_;
  std::vector<std::uint16_t> miss_table_;
};

}  // namespace flydar::slam
