#pragma once
// A finished occupancy map in the layout of ROS nav_msgs/OccupancyGrid (and idl/Slam.idl): cell
// (col, row) is data[row * width + col], row 0 at origin_y; -1 unknown, 0 free .. 100 occupied.
#include <cstdint>
#include <vector>

#include "flydar/slam/grid.hpp"
#include "flydar/slam/range_inserter.hpp"

namespace flydar::slam {

struct OccupancyMap {
  double resolution_m = 0.05;
  double origin_x_m = 0.0;  // outer corner of cell (0, 0)
  double origin_y_m = 0.0;
  int width = 0;
  int height = 0;
  std::vector<std::int8_t> data;
};

// Crops a probability grid to its known cells and converts it.
OccupancyMap to_occupancy_map(const ProbabilityGrid& grid);

}  // namespace flydar::slam
