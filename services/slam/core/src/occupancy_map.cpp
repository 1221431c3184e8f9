#include "flydar/slam/occupancy_map.hpp"

#include <cmath>

namespace flydar::slam {

OccupancyMap to_occupancy_map(const ProbabilityGrid& grid) {
  OccupancyMap map;
  map.resolution_m = grid.resolution();
  const auto box = grid.known_box();
  if (box.empty()) return map;
  map.width = box.x1 - box.x0 + 1;
  map.height = box.y1 - box.y0 + 1;
  const Eigen::Vector2d origin = grid.origin() + grid.resolution() * Eigen::Vector2d(box.x0, box.y0);
  map.origin_x_m = origin.x();
  map.origin_y_m = origin.y();
  map.data.resize(static_cast<std::size_t>(map.width) * map.height);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const std::uint16_t v = grid.value(box.x0 + x, box.y0 + y);
      map.data[static_cast<std::size_t>(y) * map.width + x] =
          v == kUnknownValue ? std::int8_t{-1}
                             : static_cast<std::int8_t>(std::lround(100.0f * value_to_probability(v)));
    }
  }
  return map;
}

}  // namespace flydar::slam
