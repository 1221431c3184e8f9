// Compact storage of finished grids: lossless round trip, smaller than the cells, and the
// loop-closure matching on the decompressed grid equal to matching on the original.
#include "flydar/slam/compact_grid.hpp"

#include <gtest/gtest.h>

#include <random>

#include "flydar/slam/fast_matcher.hpp"
#include "flydar/slam/refine_matcher.hpp"
#include "flydar/slam/submaps.hpp"
#include "test_world.hpp"

namespace flydar::slam {
namespace {

void expect_same_grid(const ProbabilityGrid& a, const ProbabilityGrid& b) {
  EXPECT_EQ(a.resolution(), b.resolution());
  EXPECT_EQ(a.origin(), b.origin());
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  for (const auto& [ka, kb] : {std::pair{a.known_box(), b.known_box()}, std::pair{a.stored_box(), b.stored_box()}}) {
    EXPECT_EQ(ka.x0, kb.x0);
    EXPECT_EQ(ka.y0, kb.y0);
    EXPECT_EQ(ka.x1, kb.x1);
    EXPECT_EQ(ka.y1, kb.y1);
  }
  EXPECT_TRUE(a.values() == b.values());
}

// The room seen from three poses, cropped as a finished submap is.
ProbabilityGrid room_grid() {
  ProbabilityGrid grid = test::map_from(test::make_room(), {{0.0, 0.0, 0.0}, {-4.0, 0.0, 0.3}, {5.0, -1.0, -0.2}});
  grid.crop_to_known();
  return grid;
}

TEST(CompactGrid, RoundTripIsExactAndSmaller) {
  ProbabilityGrid grid = room_grid();
  // Values of every kind: unknown, hit and miss chains, and the extremes of the range.
  grid.mutable_value(0, 0) = 1;
  grid.mutable_value(1, 0) = kUpdateMarker - 1;
  grid.mutable_value(2, 0) = 0x0100;
  grid.mutable_value(3, 0) = 0x00ff;
  const CompactGrid compact(grid);
  expect_same_grid(grid, compact.decompress());
  EXPECT_EQ(compact.raw_bytes(), grid.values().size() * 2);
  // The room grid (about 330 x 210 cells, walls, free space and unknown corners) compresses
  // to under a quarter of its cells (measured: 17 kB for 133 kB, a ratio of 7.6).
  EXPECT_LT(compact.memory_bytes() * 4, compact.raw_bytes());
}

TEST(CompactGrid, NoisyCellsRoundTrip) {
  // Incompressible values still round trip (the compressor's fallback path).
  ProbabilityGrid grid(0.05, {1.0, -2.0}, 64);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> value(0, kUpdateMarker - 1);
  for (auto& v : grid.mutable_values()) v = static_cast<std::uint16_t>(value(rng));
  grid.note_known(3, 4);
  grid.note_known(60, 61);
  expect_same_grid(grid, CompactGrid(grid).decompress());
}

TEST(CompactGrid, EmptyGrids) {
  const ProbabilityGrid none = CompactGrid().decompress();
  EXPECT_EQ(none.width(), 0);
  EXPECT_EQ(none.height(), 0);
  EXPECT_EQ(none.value(0, 0), kUnknownValue);
  ProbabilityGrid released(0.05, {0.0, 0.0}, 16);
  released.release();
  expect_same_grid(released, CompactGrid(released).decompress());
  EXPECT_THROW(ProbabilityGrid(0.05, {0.0, 0.0}, 4, 4, {0, 0, 3, 3}, std::vector<std::uint16_t>(15), {}),
               std::invalid_argument);
}

TEST(CompactGrid, MatchingOnTheDecompressedGridIsUnchanged) {
  const auto world = test::make_room();
  const ProbabilityGrid grid = room_grid();
  const ProbabilityGrid copy = CompactGrid(grid).decompress();
  std::mt19937 rng(11);
  test::ScanOptions o;
  o.noise_m = 0.01;
  const PointCloud points = test::points_of(test::make_scan(world, {0.9, -0.6, 0.4}, 0, o, rng));
  FastMatchOptions fo;
  fo.linear_window_m = 2.0;
  fo.angular_window_rad = 0.5;
  const Rigid2 guess{0.2, 0.1, 0.1};
  const MatchResult a = FastMatcher(grid, 7).match(guess, points, fo);
  const MatchResult b = FastMatcher(copy, 7).match(guess, points, fo);
  ASSERT_TRUE(a.ok);
  ASSERT_TRUE(b.ok);
  EXPECT_EQ(a.pose.x, b.pose.x);
  EXPECT_EQ(a.pose.y, b.pose.y);
  EXPECT_EQ(a.pose.theta, b.pose.theta);
  EXPECT_EQ(a.score, b.score);
  const MatchResult fa = refine_match(grid, a.pose, a.pose, points, RefineOptions{});
  const MatchResult fb = refine_match(copy, b.pose, b.pose, points, RefineOptions{});
  EXPECT_EQ(fa.pose.x, fb.pose.x);
  EXPECT_EQ(fa.pose.y, fb.pose.y);
  EXPECT_EQ(fa.pose.theta, fb.pose.theta);
  EXPECT_EQ(fa.score, fb.score);
  EXPECT_NEAR(fa.pose.x, 0.9, 0.05);  // and it is the right answer
  EXPECT_NEAR(fa.pose.y, -0.6, 0.05);
}

TEST(CompactGrid, FinishedSubmapKeepsOnlyTheCompressedGrid) {
  // Submaps of 2 x 2 scans: the first is finished by the fourth scan. The same scans inserted into
  // a plain grid with the same first origin, cropped, give the finished submap's cells.
  const auto world = test::make_room();
  ActiveSubmaps submaps(0.05, 2, 0.55f, 0.49f);
  const RangeInserter inserter(0.55f, 0.49f);
  std::mt19937 rng(2);
  std::shared_ptr<Submap> finished;
  ProbabilityGrid reference(0.05, {0.0, 0.0});
  for (int i = 0; i < 4; ++i) {
    ASSERT_FALSE(finished);
    const Rigid2 pose{0.3 * i, 0.1 * i, 0.05 * i};
    PointCloud local;
    for (const auto& p : test::points_of(test::make_scan(world, pose, 0, {}, rng))) {
      local.push_back((pose * p.cast<double>()).cast<float>());
    }
    inserter.insert(pose.translation().cast<float>(), local, {}, reference);
    finished = submaps.insert(pose.translation().cast<float>(), local, {});
  }
  ASSERT_TRUE(finished);
  EXPECT_TRUE(finished->finished);
  EXPECT_EQ(finished->grid.width(), 0);
  EXPECT_EQ(finished->grid.memory_bytes(), 0u);
  reference.crop_to_known();
  EXPECT_GT(reference.width(), 100);
  expect_same_grid(reference, finished->cells());
  EXPECT_LT(finished->memory_bytes() * 4, reference.memory_bytes());
}

}  // namespace
}  // namespace flydar::slam
