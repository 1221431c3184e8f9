#include "flydar/map/occupancy_map.hpp"

#include <cmath>

namespace flydar {

OccupancyMap OccupancyMap::filled(int width, int height, double resolution_m, std::int8_t value, MapOrigin origin) {
  OccupancyMap m;
  m.width = width;
  m.height = height;
  m.resolution_m = resolution_m;
  m.origin = origin;
  m.cells.assign(std::size_t(width) * std::size_t(height), value);
  return m;
}

void OccupancyMap::world_to_grid(double x_m, double y_m, double& gx, double& gy) const {
  const double dx = x_m - origin.x_m;
  const double dy = y_m - origin.y_m;
  const double c = std::cos(origin.yaw_rad);
  const double s = std::sin(origin.yaw_rad);
  gx = (c * dx + s * dy) / resolution_m;
  gy = (-s * dx + c * dy) / resolution_m;
}

void OccupancyMap::grid_to_world(double gx, double gy, double& x_m, double& y_m) const {
  const double c = std::cos(origin.yaw_rad);
  const double s = std::sin(origin.yaw_rad);
  const double lx = gx * resolution_m;
  const double ly = gy * resolution_m;
  x_m = origin.x_m + c * lx - s * ly;
  y_m = origin.y_m + s * lx + c * ly;
}

std::optional<CellIndex> OccupancyMap::cell_of(double x_m, double y_m) const {
  double gx = 0.0;
  double gy = 0.0;
  world_to_grid(x_m, y_m, gx, gy);
  if (!(gx >= 0.0 && gy >= 0.0)) return std::nullopt;  // also rejects NaN
  const double fx = std::floor(gx);
  const double fy = std::floor(gy);
  if (fx >= width || fy >= height) return std::nullopt;
  return CellIndex{static_cast<int>(fx), static_cast<int>(fy)};
}

void OccupancyMap::cell_center(int col, int row, double& x_m, double& y_m) const {
  grid_to_world(col + 0.5, row + 0.5, x_m, y_m);
}

}  // namespace flydar
