#pragma once
// Occupancy-grid pictures with world-frame overlays (trajectories, scan points, poses, edges), a
// scale bar and a legend.
//
//   plot::GridView grid{.width = w, .height = h, .resolution_m = 0.05, .origin_x_m = -10,
//                       .origin_y_m = -10, .cells = cells.data()};
//   plot::MapImage img(grid, {.px_per_cell = 2, .title = "SLAM map"});
//   img.trajectory(estimated_xy, "estimate", plot::colors::cycle(0)).pose(x, y, yaw, red);
//   img.save_png("map.png");
//
// Frames: the grid and every overlay are in the map frame (ENU: x east, y north, metres, yaw counter-
// clockwise from +x). The picture has north up. Cells follow the ROS OccupancyGrid convention: row
// 0 at the bottom (south), -1 unknown (grey), 0 free (white), 100 occupied (black), 1..99 shades in
// between; any other value is drawn as unknown and counted in invalid_cells().
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "flydar/plot/canvas.hpp"
#include "flydar/plot/png_io.hpp"

namespace flydar::plot {

// A borrowed view of an occupancy grid (no ownership; `cells` must outlive the MapImage's
// constructor only).
struct GridView {
  int width = 0;                // cells along x
  int height = 0;               // cells along y
  double resolution_m = 0.05;   // cell side
  double origin_x_m = 0.0;      // world position of the lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;
  const std::int8_t* cells = nullptr;  // width * height values, row-major, row 0 at the bottom
};

// World (metres, y up) to canvas pixels (y down, pixel centres on integers) and back.
class MapTransform {
 public:
  MapTransform() = default;
  // World point (ref_x_m, ref_y_m) lands on pixel coordinate (ref_px, ref_py); `px_per_m` pixels per metre.
  MapTransform(double ref_x_m, double ref_y_m, double ref_px, double ref_py, double px_per_m)
      : ref_x_m_(ref_x_m), ref_y_m_(ref_y_m), ref_px_(ref_px), ref_py_(ref_py), px_per_m_(px_per_m) {}
  Point to_pixel(double x_m, double y_m) const {
    return {ref_px_ + (x_m - ref_x_m_) * px_per_m_, ref_py_ - (y_m - ref_y_m_) * px_per_m_};
  }
  Point to_pixel(Point world_m) const { return to_pixel(world_m.x, world_m.y); }
  Point to_world(Point pixel) const {
    return {ref_x_m_ + (pixel.x - ref_px_) / px_per_m_, ref_y_m_ - (pixel.y - ref_py_) / px_per_m_};
  }
  double px_per_m() const { return px_per_m_; }

 private:
  double ref_x_m_ = 0.0, ref_y_m_ = 0.0, ref_px_ = 0.0, ref_py_ = 0.0, px_per_m_ = 1.0;
};

struct MapStyle {
  int px_per_cell = 2;           // magnification of each cell (>= 1)
  int max_size_px = 4096;        // larger pictures: fewer px per cell, then several cells per px
  bool crop_to_known = false;    // drop the unknown border (keeping crop_margin_cells around)
  int crop_margin_cells = 10;
  std::string title{};           // drawn in a band above the map when not empty
  bool scale_bar = true;
  bool legend = true;
  Color unknown = Color::hex(0xcdcdcd);
  Color free = colors::kWhite;
  Color occupied = colors::kBlack;
};

class MapImage {
 public:
  // Draws the grid. An empty or malformed grid (no cells, non-positive size or resolution) gives a
  // small "no map" picture with a 20 px/m transform centred on the origin; valid() tells which.
  explicit MapImage(const GridView& grid, MapStyle style = {});

  bool valid() const { return valid_; }
  const MapTransform& transform() const { return transform_; }
  // The pixels the grid occupies (the canvas minus the title band).
  PixelRect map_area() const { return area_; }
  // The picture so far (overlays included, scale bar and legend are added by render()).
  Canvas& canvas() { return canvas_; }
  std::size_t invalid_cells() const { return invalid_cells_; }

  // A polyline through world points (non-finite points break it).
  MapImage& trajectory(std::span<const Point> world_m, std::string label, Color color, double width_px = 2.0);
  // One dot per world point (scan points).
  MapImage& points(std::span<const Point> world_m, std::string label, Color color, double size_px = 3.0);
  // An arrow from (x, y) pointing along yaw (rad, counter-clockwise from +x).
  MapImage& pose(double x_m, double y_m, double yaw_rad, Color color, double length_px = 14.0,
                 std::string label = {});
  // A straight segment between two world points (e.g. a loop-closure edge), dashed if asked.
  MapImage& segment(Point a_m, Point b_m, Color color, double width_px = 1.0, bool dashed = false,
                    std::string label = {});

  // The picture with scale bar and legend.
  Canvas render() const;
  PngStatus save_png(const std::string& path) const;

 private:
  enum class Kind { kLine, kDots, kArrow, kDashed };
  struct LegendEntry {
    std::string label;
    Color color;
    Kind kind;
    double width;
  };
  void add_legend(std::string label, Color color, Kind kind, double width);
  void arrow(Canvas& c, Point tail_px, double yaw_rad, double length_px, Color color) const;

  Canvas canvas_;
  MapTransform transform_;
  PixelRect area_;
  MapStyle style_;
  bool valid_ = false;
  std::size_t invalid_cells_ = 0;
  std::vector<LegendEntry> legend_;
};

}  // namespace flydar::plot
