// Ray casts against a small hand-made map, compared with distances computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flydar/sim/world.hpp"

namespace flydar::sim {
namespace {

// 10 x 10 cells of 0.1 m from (0, 0): a wall filling column 7 (x in [0.7, 0.8]) and one block at
// cell (3, 8) (x in [0.3, 0.4], y in [0.8, 0.9]).
World small_world(MapOrigin origin = {}) {
  OccupancyMap m = OccupancyMap::filled(10, 10, 0.1, OccupancyMap::kFree, origin);
  for (int row = 0; row < 10; ++row) m.set(7, row, OccupancyMap::kOccupied);
  m.set(3, 8, OccupancyMap::kOccupied);
  return World(m);
}

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(RayCast, AxisAlignedHitsCellEdges) {
  const World w = small_world();
  RayHit h = w.cast(0.25, 0.55, 1, 0, 10);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.45, 1e-12);  // 0.7 - 0.25
  EXPECT_EQ(h.cell, (CellIndex{7, 5}));
  EXPECT_NEAR(h.incidence_rad, 0.0, 1e-12);

  h = w.cast(0.35, 0.15, 0, 1, 10);  // up into the block's bottom edge at y = 0.8
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.65, 1e-12);
  EXPECT_EQ(h.cell, (CellIndex{3, 8}));

  EXPECT_FALSE(w.cast(0.25, 0.55, -1, 0, 10).hit);   // leaves the map
  EXPECT_FALSE(w.cast(0.25, 0.55, 1, 0, 0.44).hit);  // wall beyond the maximum range
  EXPECT_TRUE(w.cast(0.25, 0.55, 1, 0, 0.46).hit);
}

TEST(RayCast, ObliqueRaysAndIncidence) {
  const World w = small_world();
  // 45 deg from (0.05, 0.12): y = x + 0.07 meets x = 0.7 at y = 0.77, distance 0.65 * sqrt(2).
  const double d = 1.0 / std::sqrt(2.0);
  RayHit h = w.cast(0.05, 0.12, d, d, 10);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.65 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(h.cell, (CellIndex{7, 7}));
  EXPECT_NEAR(h.incidence_rad, 45 * kDeg, 1e-12);

  // 5 deg right of +y from (0.35, 0.25): reaches y = 0.8 after 0.55 / cos 5 deg at x = 0.398.
  h = w.cast(0.35, 0.25, std::sin(5 * kDeg), std::cos(5 * kDeg), 10);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.55 / std::cos(5 * kDeg), 1e-12);
  EXPECT_EQ(h.cell, (CellIndex{3, 8}));
  EXPECT_NEAR(h.incidence_rad, 5 * kDeg, 1e-12);

  // 30 deg above +x from (0.1, 0.2): meets x = 0.7 at y = 0.2 + 0.6 tan 30 = 0.546.
  h = w.cast(0.1, 0.2, std::cos(30 * kDeg), std::sin(30 * kDeg), 10);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.6 / std::cos(30 * kDeg), 1e-12);
  EXPECT_NEAR(h.incidence_rad, 30 * kDeg, 1e-12);
}

TEST(RayCast, OriginInsideWallOutsideMapAndRotatedGrid) {
  const World w = small_world();
  RayHit h = w.cast(0.75, 0.5, 1, 0, 10);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.distance_m, 0.0);

  h = w.cast(-0.5, 0.55, 1, 0, 10);  // from outside: enters at x = 0, wall at 0.7
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 1.2, 1e-9);
  EXPECT_FALSE(w.cast(-0.5, 0.55, 1, 0, 1.1).hit);
  EXPECT_FALSE(w.cast(-0.5, 1.55, 1, 0, 10).hit);  // passes above the map

  // The same grid yawed +90 deg about the map origin: grid x runs along map +y.
  const World r = small_world(MapOrigin{0.0, 0.0, std::numbers::pi / 2});
  h = r.cast(-0.55, 0.25, 0, 1, 10);  // grid (2.5, 5.5) heading along grid +x
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.45, 1e-9);
  EXPECT_EQ(h.cell, (CellIndex{7, 5}));
}

TEST(RayCast, UnknownCellsLetTheBeamPass) {
  OccupancyMap m = OccupancyMap::filled(10, 1, 0.1, OccupancyMap::kUnknown);
  m.set(9, 0, 100);
  m.set(4, 0, 49);  // below the occupied threshold (50)
  const World w(m);
  const RayHit h = w.cast(0.05, 0.05, 1, 0, 10);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance_m, 0.85, 1e-12);
}

TEST(RayCast, ClearanceIsDistanceToNearestWallEdge) {
  const World w = small_world();
  EXPECT_NEAR(w.clearance_m(0.55, 0.55, 1.0), 0.15, 1e-12);
  EXPECT_NEAR(w.clearance_m(0.35, 0.6, 1.0), 0.2, 1e-12);                                   // block below-edge
  EXPECT_NEAR(w.clearance_m(0.1, 0.3, 0.2), 0.2, 1e-12);                                    // nothing within 0.2
  EXPECT_NEAR(w.clearance_m(0.5, 0.95, 1.0), std::hypot(0.1, 0.05), 1e-12);                // block's corner
  EXPECT_EQ(w.clearance_m(0.75, 0.5, 1.0), 0.0);
}

}  // namespace
}  // namespace flydar::sim
