#include "flydar/slam/grid.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace flydar::slam
