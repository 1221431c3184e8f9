// SLAM map pictures through common/plot, and maps read back through common/map.
#include "flydar/eval/slam/map_picture.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "flydar/map/map_io.hpp"
#include "flydar/plot/png_io.hpp"
#include "flydar/slam/map_io.hpp"

namespace flydar::eval::slam {
namespace {

std::string temp(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("flydar_slam_picture_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// 4 x 3 m at 5 cm: unknown border, free inside, an occupied wall along the top.
flydar::slam::OccupancyMap room() {
  flydar::slam::OccupancyMap m;
  m.resolution_m = 0.05;
  m.origin_x_m = -1.0;
  m.origin_y_m = -0.5;
  m.width = 80;
  m.height = 60;
  m.data.assign(80 * 60, -1);
  for (int y = 5; y < 55; ++y)
    for (int x = 5; x < 75; ++x) m.data[static_cast<std::size_t>(y * 80 + x)] = y >= 52 ? 97 : 3;
  return m;
}

TEST(MapPicture, DrawsThePathsOverTheMap) {
  const std::string png = temp("room.png");
  const std::vector<flydar::slam::Rigid2> path{{0.0, 0.5, 0.0}, {2.0, 0.5, 0.0}, {2.0, 1.5, 0.0}};
  write_map_picture(png, room(), {{path, "path", plot::colors::cycle(1), 3.0}}, "room");
  plot::Canvas canvas;
  ASSERT_TRUE(plot::read_png(png, canvas));
  std::size_t path_pixels = 0, dark = 0;
  for (int y = 0; y < canvas.height(); ++y) {
    for (int x = 0; x < canvas.width(); ++x) {
      const plot::Color c = canvas.pixel(x, y);
      path_pixels += c == plot::colors::cycle(1);
      dark += c.r < 40 && c.r == c.g && c.g == c.b;  // the wall (97: nearly black)
    }
  }
  // 3 m of path at 2 px per 5 cm cell, 3 px wide: ~360 pixels (plus the legend's sample).
  EXPECT_GT(path_pixels, 250u);
  EXPECT_GT(dark, 140u);  // the wall: 70 cells x 3 rows at 2 x 2 px, at least in part
  EXPECT_THROW(write_map_picture("/nonexistent/dir/x.png", room(), {}), std::runtime_error);
}

TEST(MapPicture, MapsReadBackThroughCommonMap) {
  const std::string prefix = temp("room");
  flydar::slam::write_map_pgm_yaml(prefix, room());
  const flydar::slam::OccupancyMap back = from_common_map(load_map(prefix + ".yaml"));
  const auto orig = room();
  EXPECT_EQ(back.width, orig.width);
  EXPECT_EQ(back.height, orig.height);
  EXPECT_DOUBLE_EQ(back.resolution_m, orig.resolution_m);
  EXPECT_DOUBLE_EQ(back.origin_x_m, orig.origin_x_m);
  EXPECT_DOUBLE_EQ(back.origin_y_m, orig.origin_y_m);
  ASSERT_EQ(back.data.size(), orig.data.size());
  for (std::size_t i = 0; i < orig.data.size(); ++i) {
    // map_server's trinary reading of the probabilities the core wrote.
    const std::int8_t expected = orig.data[i] < 0 ? -1 : orig.data[i] > 65 ? 100 : orig.data[i] < 20 ? 0 : -1;
    ASSERT_EQ(back.data[i], expected) << "cell " << i;
  }
  flydar::OccupancyMap rotated = flydar::OccupancyMap::filled(4, 4, 0.05);
  rotated.origin.yaw_rad = 0.1;
  EXPECT_THROW(from_common_map(rotated), std::invalid_argument);
}

}  // namespace
}  // namespace flydar::eval::slam
