#include "flydar/eval/slam/map_picture.hpp"

#include <stdexcept>

#include "flydar/plot/map_render.hpp"

namespace flydar::eval::slam {

void write_map_picture(const std::string& path, const flydar::slam::OccupancyMap& map,
                       const std::vector<PathOverlay>& paths, const std::string& title) {
  const plot::GridView grid{map.width, map.height, map.resolution_m, map.origin_x_m, map.origin_y_m, map.data.data()};
  plot::MapImage image(grid, {.px_per_cell = 2, .crop_to_known = true, .title = title});
  for (const auto& p : paths) {
    std::vector<plot::Point> points;
    points.reserve(p.poses.size());
    for (const auto& pose : p.poses) points.push_back({pose.x, pose.y});
    image.trajectory(points, p.label, p.color, p.width_px);
  }
  if (const auto status = image.save_png(path); !status) throw std::runtime_error(status.error);
}

flydar::slam::OccupancyMap from_common_map(const flydar::OccupancyMap& map) {
  if (map.origin.yaw_rad != 0.0) throw std::invalid_argument("map origin is rotated: not a SLAM map");
  flydar::slam::OccupancyMap out;
  out.resolution_m = map.resolution_m;
  out.origin_x_m = map.origin.x_m;
  out.origin_y_m = map.origin.y_m;
  out.width = map.width;
  out.height = map.height;
  out.data = map.cells;
  return out;
}

}  // namespace flydar::eval::slam
