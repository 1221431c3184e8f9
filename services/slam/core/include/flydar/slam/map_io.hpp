#pragma once
// Writing maps: PGM + YAML in the form of ROS map_server (image row 0 at the top, i.e. the map's
// highest y; free 254, occupied 0, unknown 205), and PNG pictures of a map with trajectories.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "flydar/slam/occupancy_map.hpp"
#include "flydar/slam/rigid2.hpp"

namespace flydar::slam {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // row-major RGB, row 0 at the top
  void set(int x, int y, std::array<std::uint8_t, 3> c);
};

// Writes PREFIX.pgm and PREFIX.yaml. Throws std::runtime_error if it cannot write.
void write_map_pgm_yaml(const std::string& prefix, const OccupancyMap& map);
// The map as a grey picture (white free, black occupied, grey unknown), `scale` pixels per cell.
RgbImage render_map(const OccupancyMap& map, int scale = 1);
// The same with at most `max_side_px` pixels on the longer side: one pixel per block of
// `cells_per_pixel(map, max_side_px)` x that many cells, showing the block's most occupied known cell
// (a diverged run's map can span hundreds of metres: 8742 x 7503 cells were 197 MB of RGB).
int cells_per_pixel(const OccupancyMap& map, int max_side_px);
RgbImage render_map_within(const OccupancyMap& map, int max_side_px);
// Draws a polyline of positions (m, map frame) onto a picture of the map at `pixels_per_cell`
// (render_map: its scale; render_map_within: 1 / cells_per_pixel).
void draw_path(RgbImage& image, const OccupancyMap& map, double pixels_per_cell, const std::vector<Rigid2>& poses,
               std::array<std::uint8_t, 3> color);
void write_png(const std::string& path, const RgbImage& image);

}  // namespace flydar::slam
