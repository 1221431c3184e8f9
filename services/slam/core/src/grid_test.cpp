#include "flydar/slam/grid.hpp"

#include <gtest/gtest.h>

#include "flydar/slam/map_io.hpp"
#include "flydar/slam/range_inserter.hpp"

namespace flydar::slam {
namespace {

TEST(ProbabilityGrid, ValueMappingRoundTrips) {
  EXPECT_EQ(value_to_probability(kUnknownValue), kMinProbability);
  for (float p : {0.1f, 0.3f, 0.5f, 0.77f, 0.9f}) EXPECT_NEAR(value_to_probability(probability_to_value(p)), p, 1e-4f);
  EXPECT_NEAR(value_to_probability(probability_to_value(0.99f)), kMaxProbability, 1e-6f);  // clamped
}

TEST(ProbabilityGrid, OddsUpdateMatchesBayes) {
  const auto hit = odds_update_table(0.55f);
  const std::uint16_t v = probability_to_value(0.5f);
  const float p = value_to_probability(static_cast<std::uint16_t>(hit[v] - kUpdateMarker));
  EXPECT_NEAR(p, 0.55f, 1e-3f);
  // From unknown, one observation sets the observation's probability.
  EXPECT_NEAR(value_to_probability(static_cast<std::uint16_t>(hit[kUnknownValue] - kUpdateMarker)), 0.55f, 1e-3f);
}

TEST(ProbabilityGrid, GrowingKeepsCellsInPlace) {
  ProbabilityGrid grid(0.1, {0.0, 0.0}, 16);
  const Eigen::Vector2f p(0.25f, -0.35f);
  Eigen::Array2i c = grid.cell_of(p);
  grid.mutable_value(c.x(), c.y()) = 1234;
  grid.note_known(c.x(), c.y());
  grid.grow_to_include({-20.0f, 30.0f});
  c = grid.cell_of(p);
  EXPECT_EQ(grid.value(c.x(), c.y()), 1234);
  EXPECT_TRUE(grid.contains(grid.cell_of({-20.0f, 30.0f}).x(), grid.cell_of({-20.0f, 30.0f}).y()));
  const auto box = grid.known_box();
  EXPECT_EQ(box.x0, c.x());
  EXPECT_EQ(box.y1, c.y());
  grid.crop_to_known(1);
  EXPECT_EQ(grid.width(), 3);
  c = grid.cell_of(p);
  EXPECT_EQ(grid.value(c.x(), c.y()), 1234);
}

TEST(ProbabilityGrid, StoresOnlyAWindowAroundWrittenCells) {
  // A 120 m diagonal ray from the origin doubles the extent (half on each side) to 4096 x 4096
  // cells, but only the cells around the points passed to grow_to_include() are stored.
  ProbabilityGrid grid(0.05, {0.0, 0.0}, 128);
  const Eigen::Vector2f far(85.0f, 85.0f);
  grid.grow_to_include({0.0f, 0.0f});
  grid.grow_to_include(far);
  EXPECT_EQ(grid.width(), 4096);
  EXPECT_EQ(grid.height(), 4096);
  const auto stored = grid.stored_box();
  const Eigen::Array2i a = grid.cell_of({0.0f, 0.0f}), b = grid.cell_of(far);
  EXPECT_TRUE(grid.stored(a.x(), a.y()));
  EXPECT_TRUE(grid.stored(b.x(), b.y()));
  EXPECT_LT(stored.x1 - stored.x0, 2000);  // 1700 cells from the origin to the point, and the margins
  EXPECT_LT(grid.memory_bytes() * 4, 2u * static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height()));
  // Cells outside the window read as unknown; cells inside keep their values as the grid grows.
  grid.mutable_value(b.x(), b.y()) = 777;
  grid.note_known(b.x(), b.y());
  EXPECT_EQ(grid.value(grid.width() - 1, 0), kUnknownValue);
  grid.grow_to_include({-60.0f, -60.0f});
  const Eigen::Array2i b2 = grid.cell_of(far);
  EXPECT_EQ(grid.value(b2.x(), b2.y()), 777);
  EXPECT_TRUE(grid.stored(grid.cell_of({-60.0f, -60.0f}).x(), grid.cell_of({-60.0f, -60.0f}).y()));
  // Cropping keeps the written cell and makes the window the whole (cropped) grid.
  grid.crop_to_known(2);
  EXPECT_EQ(grid.width(), 5);
  const auto cropped = grid.stored_box();
  EXPECT_EQ(cropped.x0, 0);
  EXPECT_EQ(cropped.x1, 4);
  EXPECT_EQ(grid.value(2, 2), 777);
}

TEST(RangeInserter, HitsAndFreeSpaceOncePerScan) {
  ProbabilityGrid grid(0.1, {0.0, 0.0}, 32);
  const RangeInserter inserter(0.55f, 0.49f);
  // Two returns in the same cell: one hit update only.
  const PointCloud returns = {{1.02f, 0.01f}, {1.04f, 0.02f}};
  inserter.insert({0.0f, 0.0f}, returns, {}, grid);
  const auto hit = grid.cell_of(returns[0]);
  EXPECT_NEAR(grid.probability(hit.x(), hit.y()), 0.55f, 1e-3f);
  const auto free = grid.cell_of({0.5f, 0.005f});
  EXPECT_NEAR(grid.probability(free.x(), free.y()), 0.49f, 1e-3f);
  // A cell behind the return stays unknown.
  const auto behind = grid.cell_of({1.5f, 0.01f});
  EXPECT_EQ(grid.value(behind.x(), behind.y()), kUnknownValue);
  // A no-return ray marks free space only.
  inserter.insert({0.0f, 0.0f}, {}, {{0.0f, 2.0f}}, grid);
  const auto up = grid.cell_of({0.0f, 1.0f});
  EXPECT_NEAR(grid.probability(up.x(), up.y()), 0.49f, 1e-3f);
  for (auto v : grid.values()) EXPECT_LT(v, kUpdateMarker);  // markers cleared
}

TEST(MapPicture, LargeMapsAreReducedKeepingOccupiedCells) {
  OccupancyMap map;
  map.resolution_m = 0.05;
  map.width = 9000;
  map.height = 4;
  map.data.assign(static_cast<std::size_t>(map.width) * map.height, 0);  // free
  map.data[static_cast<std::size_t>(1) * map.width + 8999] = 100;        // one wall cell
  for (int x = 0; x < 3; ++x) map.data[static_cast<std::size_t>(3) * map.width + x] = -1;  // an unknown block
  map.data[0] = -1;  // one unknown cell among free ones
  EXPECT_EQ(cells_per_pixel(map, 4096), 3);
  const RgbImage img = render_map_within(map, 4096);
  EXPECT_EQ(img.width, 3000);
  EXPECT_EQ(img.height, 2);
  auto pixel = [&](int x, int y) { return img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 3]; };
  EXPECT_EQ(pixel(2999, 1), 0);    // the block with the wall cell is black (row 0 of the picture is the top)
  EXPECT_EQ(pixel(2998, 1), 255);  // free
  EXPECT_EQ(pixel(0, 1), 255);     // a block of free cells and one unknown shows free
  EXPECT_EQ(pixel(0, 0), 200);     // a block of unknown cells shows unknown
  EXPECT_EQ(pixel(1, 0), 255);
  // A map that fits is drawn cell for cell, as render_map.
  map.width = 100;
  map.data.resize(400);
  EXPECT_EQ(cells_per_pixel(map, 4096), 1);
  EXPECT_EQ(render_map_within(map, 4096).pixels, render_map(map).pixels);
}

}  // namespace
}  // namespace flydar::slam
