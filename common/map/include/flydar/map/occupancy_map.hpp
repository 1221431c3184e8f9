#pragma once
// A 2D occupancy grid in the ROS convention (nav_msgs/OccupancyGrid, map_server):
//  - cell (col, row) is cells[row * width + col]; col grows along the map's x axis, row along y;
//  - row 0 lies at origin.y: it is the BOTTOM row of the map image (images store their top row first);
//  - origin is the pose of cell (0, 0)'s outer corner (x, y in m, yaw in rad CCW from the map x axis);
//  - values: -1 unknown, 0 free .. 100 occupied.
// In Flydar the map frame is ENU (x magnetic east, y magnetic north), see idl/Slam.idl.
#include <cstdint>
#include <optional>
#include <vector>

namespace flydar {

struct MapOrigin {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

struct CellIndex {
  int col = 0;
  int row = 0;
  bool operator==(const CellIndex&) const = default;
};

struct OccupancyMap {
  static constexpr std::int8_t kUnknown = -1;
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;

  double resolution_m = 0.05;          // cell edge, m
  MapOrigin origin;                    // pose of cell (0,0)'s outer corner
  int width = 0;                       // cells along x
  int height = 0;                      // cells along y
  std::vector<std::int8_t> cells;      // width * height values, row 0 = bottom (origin.y)

  // A width x height map filled with `value`.
  static OccupancyMap filled(int width, int height, double resolution_m, std::int8_t value = kFree,
                             MapOrigin origin = {});

  bool valid() const { return width > 0 && height > 0 && resolution_m > 0 && cells.size() == std::size_t(width) * std::size_t(height); }
  bool contains(int col, int row) const { return col >= 0 && row >= 0 && col < width && row < height; }
  // Value of a cell; kUnknown outside the grid.
  std::int8_t at(int col, int row) const { return contains(col, row) ? cells[std::size_t(row) * std::size_t(width) + std::size_t(col)] : kUnknown; }
  // Sets a cell; ignored outside the grid.
  void set(int col, int row, std::int8_t value) {
    if (contains(col, row)) cells[std::size_t(row) * std::size_t(width) + std::size_t(col)] = value;
  }

  // Map-frame point -> position in grid units (cells, continuous; (0,0) = outer corner of cell (0,0)),
  // honouring origin yaw.
  void world_to_grid(double x_m, double y_m, double& gx, double& gy) const;
  void grid_to_world(double gx, double gy, double& x_m, double& y_m) const;
  // The cell containing a map-frame point, or nullopt outside the grid.
  std::optional<CellIndex> cell_of(double x_m, double y_m) const;
  // Map-frame centre of a cell.
  void cell_center(int col, int row, double& x_m, double& y_m) const;
  // Size of the covered area, m.
  double width_m() const { return width * resolution_m; }
  double height_m() const { return height * resolution_m; }
};

}  // namespace flydar
