#include "flydar/map/occupancy_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace flydar {
namespace {

TEST(OccupancyMap, CellOfHonoursOriginAndResolution) {
  OccupancyMap m = OccupancyMap::filled(10, 5, 0.1, OccupancyMap::kFree, MapOrigin{-1.0, 2.0, 0.0});
  auto c = m.cell_of(-0.95, 2.05);
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, (CellIndex{0, 0}));
  c = m.cell_of(-0.05, 2.45);
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, (CellIndex{9, 4}));
  EXPECT_FALSE(m.cell_of(0.0001, 2.2));    // just past the right edge (x = 0.0)
  EXPECT_FALSE(m.cell_of(-0.5, 1.9999));   // below the bottom row
  EXPECT_FALSE(m.cell_of(std::nan(""), 2.2));
  double x = 0, y = 0;
  m.cell_center(3, 2, x, y);
  EXPECT_NEAR(x, -1.0 + 0.35, 1e-12);
  EXPECT_NEAR(y, 2.0 + 0.25, 1e-12);
}

TEST(OccupancyMap, RotatedOrigin) {
  // Origin yawed +90 deg: the grid's x axis points along map +y.
  OccupancyMap m = OccupancyMap::filled(4, 4, 1.0, OccupancyMap::kFree, MapOrigin{0.0, 0.0, std::numbers::pi / 2});
  auto c = m.cell_of(-0.5, 2.5);  // 2.5 along grid x, 0.5 along grid y
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, (CellIndex{2, 0}));
  double x = 0, y = 0;
  m.grid_to_world(2.5, 0.5, x, y);
  EXPECT_NEAR(x, -0.5, 1e-12);
  EXPECT_NEAR(y, 2.5, 1e-12);
}

TEST(OccupancyMap, AtAndSetOutsideAreSafe) {
  OccupancyMap m = OccupancyMap::filled(2, 3, 0.05);
  m.set(1, 2, OccupancyMap::kOccupied);
  m.set(5, 5, OccupancyMap::kOccupied);  // ignored
  EXPECT_EQ(m.at(1, 2), OccupancyMap::kOccupied);
  EXPECT_EQ(m.cells[2 * 2 + 1], OccupancyMap::kOccupied);
  EXPECT_EQ(m.at(-1, 0), OccupancyMap::kUnknown);
  EXPECT_EQ(m.at(2, 0), OccupancyMap::kUnknown);
  EXPECT_TRUE(m.valid());
  m.cells.pop_back();
  EXPECT_FALSE(m.valid());
}

}  // namespace
}  // namespace flydar
