#include "flydar/plot/map_render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace flydar::plot {
namespace {

constexpr Color kRed = Color::hex(0xff0000);

// A 10 x 8 grid at 0.5 m with its lower-left corner at (-1, 2): all free, cell (2, 1) occupied,
// (5, 6) unknown, (7, 3) half occupied.
struct SmallGrid {
  std::vector<std::int8_t> cells = std::vector<std::int8_t>(80, 0);
  SmallGrid() {
    at(2, 1) = 100;
    at(5, 6) = -1;
    at(7, 3) = 50;
  }
  std::int8_t& at(int col, int row) { return cells[static_cast<std::size_t>(row * 10 + col)]; }
  GridView view() const {
    return {.width = 10, .height = 8, .resolution_m = 0.5, .origin_x_m = -1.0, .origin_y_m = 2.0,
            .cells = cells.data()};
  }
};

Point pixel_of_cell_centre(const MapImage& img, int col, int row) {
  return img.transform().to_pixel(-1.0 + (col + 0.5) * 0.5, 2.0 + (row + 0.5) * 0.5);
}

TEST(MapImage, CellsLandAtTheExpectedPixels) {
  SmallGrid g;
  MapImage img(g.view(), {.px_per_cell = 3});
  const Canvas& c = img.canvas();
  ASSERT_EQ(c.width(), 30);
  ASSERT_EQ(c.height(), 24);
  // Cell (2, 1): columns 6..8; row 1 from the bottom of 8 -> image rows (8 - 1 - 1) * 3 = 18..20.
  for (int y = 18; y <= 20; ++y) {
    for (int x = 6; x <= 8; ++x) EXPECT_EQ(c.pixel(x, y), colors::kBlack) << x << "," << y;
  }
  EXPECT_EQ(c.pixel(5, 19), colors::kWhite);
  EXPECT_EQ(c.pixel(7, 17), colors::kWhite);
  EXPECT_EQ(c.pixel(7, 21), colors::kWhite);
  EXPECT_EQ(c.pixel(5 * 3 + 1, (8 - 1 - 6) * 3 + 1), MapStyle{}.unknown);
  const Color half = c.pixel(7 * 3 + 1, (8 - 1 - 3) * 3 + 1);
  EXPECT_NEAR(half.r, 128, 1);
  EXPECT_EQ(half.r, half.b);
}

TEST(MapImage, WorldPointsMapToPixelsAndBack) {
  SmallGrid g;
  MapImage img(g.view(), {.px_per_cell = 3});
  const Point p = pixel_of_cell_centre(img, 2, 1);
  EXPECT_DOUBLE_EQ(p.x, 7.0);
  EXPECT_DOUBLE_EQ(p.y, 19.0);
  const Point lower_left = img.transform().to_pixel(-1.0, 2.0);  // the grid's outer corner
  EXPECT_DOUBLE_EQ(lower_left.x, -0.5);
  EXPECT_DOUBLE_EQ(lower_left.y, 23.5);
  const Point w = img.transform().to_world({12.0, 5.0});
  const Point back = img.transform().to_pixel(w);
  EXPECT_NEAR(back.x, 12.0, 1e-12);
  EXPECT_NEAR(back.y, 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(img.transform().px_per_m(), 6.0);

  const Point world[] = {{0.25, 2.75}};
  img.points(world, "hit", kRed, 2.0);
  EXPECT_EQ(img.canvas().pixel(7, 19), kRed);
  EXPECT_EQ(img.canvas().pixel(10, 19), colors::kWhite);
}

TEST(MapImage, TrajectoryAndPoseDrawInWorldCoordinates) {
  SmallGrid g;
  MapImage img(g.view(), {.px_per_cell = 4});
  const Point path[] = {{0.0, 3.0625}, {3.0, 3.0625}};  // along a pixel row (8 px/m)
  img.trajectory(path, "path", kRed, 1.0);
  const Point mid = img.transform().to_pixel(1.5, 3.0625);
  EXPECT_TRUE(img.canvas().pixel(static_cast<int>(std::lround(mid.x)), static_cast<int>(std::lround(mid.y))).g < 80);
  MapImage posed(g.view(), {.px_per_cell = 4});
  posed.pose(1.0, 4.0, std::numbers::pi / 2, kRed, 12.0);  // pointing north = up in the picture
  const Point tail = posed.transform().to_pixel(1.0, 4.0);
  EXPECT_EQ(posed.canvas().pixel(static_cast<int>(tail.x), static_cast<int>(tail.y) - 9), kRed);
  EXPECT_EQ(posed.canvas().pixel(static_cast<int>(tail.x), static_cast<int>(tail.y) + 6), colors::kWhite);
}

TEST(MapImage, TitleBandShiftsTheMapAndTheTransform) {
  SmallGrid g;
  MapImage img(g.view(), {.px_per_cell = 3, .title = "map"});
  const PixelRect a = img.map_area();
  EXPECT_GT(a.y0, 10);
  EXPECT_EQ(a.height(), 24);
  const Point p = pixel_of_cell_centre(img, 2, 1);
  EXPECT_EQ(img.canvas().pixel(static_cast<int>(p.x), static_cast<int>(p.y)), colors::kBlack);
}

TEST(MapImage, CropToKnownKeepsCellsInPlace) {
  std::vector<std::int8_t> cells(100 * 100, -1);
  for (int r = 40; r < 50; ++r) {
    for (int c = 30; c < 45; ++c) cells[static_cast<std::size_t>(r * 100 + c)] = 0;
  }
  cells[static_cast<std::size_t>(45 * 100 + 33)] = 100;
  const GridView view{.width = 100, .height = 100, .resolution_m = 0.1, .origin_x_m = 0, .origin_y_m = 0,
                      .cells = cells.data()};
  MapImage img(view, {.px_per_cell = 1, .crop_to_known = true, .crop_margin_cells = 2});
  EXPECT_EQ(img.canvas().width(), 15 + 4);
  EXPECT_EQ(img.canvas().height(), 10 + 4);
  const Point p = img.transform().to_pixel(3.35, 4.55);  // centre of cell (33, 45)
  EXPECT_EQ(img.canvas().pixel(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))), colors::kBlack);
}

TEST(MapImage, LargeGridsShrinkToTheSizeLimit) {
  std::vector<std::int8_t> cells(100 * 100, 0);
  cells[static_cast<std::size_t>(10 * 100 + 50)] = 100;  // one occupied cell survives shrinking
  const GridView view{.width = 100, .height = 100, .resolution_m = 0.1, .origin_x_m = 0, .origin_y_m = 0,
                      .cells = cells.data()};
  MapImage img(view, {.px_per_cell = 4, .max_size_px = 32});
  EXPECT_EQ(img.canvas().width(), 25);
  EXPECT_DOUBLE_EQ(img.transform().px_per_m(), 2.5);
  const Point p = img.transform().to_pixel(5.05, 1.05);
  EXPECT_EQ(img.canvas().pixel(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))), colors::kBlack);
}

TEST(MapImage, MalformedInputIsSafe) {
  MapImage none(GridView{});
  EXPECT_FALSE(none.valid());
  EXPECT_FALSE(none.canvas().empty());
  const Point pts[] = {{0, 0}, {1, 1}};
  none.trajectory(pts, "t", kRed).pose(0, 0, std::nan(""), kRed);
  EXPECT_FALSE(none.render().empty());

  std::vector<std::int8_t> cells{0, 100, -7, 101};
  MapImage odd({.width = 2, .height = 2, .resolution_m = 1.0, .cells = cells.data()}, {.px_per_cell = 1});
  EXPECT_TRUE(odd.valid());
  EXPECT_EQ(odd.invalid_cells(), 2u);
  EXPECT_EQ(odd.canvas().pixel(0, 0), MapStyle{}.unknown);  // row 1 (top), col 0 = -7
  EXPECT_EQ(MapImage({.width = 2, .height = 2, .resolution_m = 0.0, .cells = cells.data()}).valid(), false);
}

TEST(MapImage, RenderAddsScaleBarAndLegend) {
  std::vector<std::int8_t> cells(200 * 150, 0);
  MapImage img({.width = 200, .height = 150, .resolution_m = 0.05, .cells = cells.data()}, {.px_per_cell = 2});
  const Point pts[] = {{1, 1}, {2, 2}};
  img.trajectory(pts, "trajectory", kRed);
  const Canvas plain = img.canvas();
  const Canvas full = img.render();
  auto changed = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) n += plain.pixel(x, y) != full.pixel(x, y);
    }
    return n;
  };
  EXPECT_GT(changed(0, 240, 100, 300), 50);     // scale bar, lower left
  EXPECT_GT(changed(250, 0, 400, 50), 50);      // legend, upper right
  EXPECT_EQ(changed(150, 120, 250, 180), 0);    // the middle is left alone
}

}  // namespace
}  // namespace flydar::plot
