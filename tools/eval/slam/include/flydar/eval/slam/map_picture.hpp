#pragma once
// Pictures of SLAM maps with trajectories, drawn by common/plot (north up, scale bar, legend), and
// the SLAM core's map from common/map's OccupancyMap (both use the ROS OccupancyGrid layout:
// row 0 at the bottom, -1 unknown, 0 free .. 100 occupied).
#include <string>
#include <vector>

#include "flydar/map/occupancy_map.hpp"
#include "flydar/plot/canvas.hpp"
#include "flydar/slam/occupancy_map.hpp"
#include "flydar/slam/rigid2.hpp"

namespace flydar::eval::slam {

struct PathOverlay {
  std::vector<flydar::slam::Rigid2> poses;  // map frame
  std::string label;
  plot::Color color;
  double width_px = 2.0;
};

// Writes a PNG of the map (cropped to its known cells) with the paths drawn over it, in order.
// Throws std::runtime_error naming the file if it cannot be written.
void write_map_picture(const std::string& path, const flydar::slam::OccupancyMap& map,
                       const std::vector<PathOverlay>& paths, const std::string& title = "");

// common/map's map (e.g. read back by flydar::load_map) as the SLAM core's map. Throws
// std::invalid_argument for a rotated origin (the core's maps are axis-aligned).
flydar::slam::OccupancyMap from_common_map(const flydar::OccupancyMap& map);

}  // namespace flydar::eval::slam
