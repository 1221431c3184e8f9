// Scan matching: the local matcher recovers a known offset; branch and bound finds a planted loop
// and agrees with exhaustive search.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "flydar/slam/correlative_matcher.hpp"
#include "flydar/slam/fast_matcher.hpp"
#include "flydar/slam/point_filter.hpp"
#include "flydar/slam/range_inserter.hpp"
#include "flydar/slam/refine_matcher.hpp"
#include "test_world.hpp"

namespace flydar::slam {
namespace {

using test::map_from;

TEST(ScanMatcher, RecoversAKnownOffset) {
  const auto world = test::make_room();
  const ProbabilityGrid grid = map_from(world, {{0.0, 0.0, 0.0}, {-4.0, 0.0, 0.3}, {5.0, -1.0, -0.2}});
  std::mt19937 rng(7);
  test::ScanOptions o;
  o.noise_m = 0.01;
  const Rigid2 truth{0.63, 0.41, 0.12};
  const Scan s = test::make_scan(world, truth, 0, o, rng);
  const PointCloud points = adaptive_voxel_filter(test::points_of(s), 200, 0.5f);
  const Rigid2 prediction{0.55, 0.48, 0.0};  // 8 cm and 7 degrees off
  const MatchResult coarse = correlative_match(grid, prediction, points, CorrelativeOptions{});
  ASSERT_TRUE(coarse.ok);
  EXPECT_NEAR(coarse.pose.x, truth.x, 0.05);
  EXPECT_NEAR(coarse.pose.y, truth.y, 0.05);
  EXPECT_NEAR(coarse.pose.theta, truth.theta, 0.01);
  const MatchResult fine = refine_match(grid, coarse.pose, coarse.pose, points, RefineOptions{});
  // Within 2 cm (0.4 cell) and 0.2 degrees: better than the 5 cm grid of the coarse search.
  EXPECT_NEAR(fine.pose.x, truth.x, 0.02);
  EXPECT_NEAR(fine.pose.y, truth.y, 0.02);
  EXPECT_NEAR(fine.pose.theta, truth.theta, 0.0035);
  EXPECT_GT(fine.score, 0.5);
}

TEST(ScanMatcher, RefinementIsNotPinnedToTheGrid) {
  const auto world = test::make_room();
  const ProbabilityGrid grid = map_from(world, {{0.0, 0.0, 0.0}, {2.0, 1.0, 1.0}});
  std::mt19937 rng(3);
  const Rigid2 truth{1.013, 0.527, 0.031};  // between cell centres
  const PointCloud points = test::points_of(test::make_scan(world, truth, 0, {}, rng));
  RefineOptions ro;
  ro.translation_weight = 1.0;
  ro.rotation_weight = 1.0;
  const Rigid2 start{1.0, 0.5, 0.0};
  const MatchResult fine = refine_match(grid, start, start, points, ro);
  EXPECT_NEAR(fine.pose.x, truth.x, 0.015);
  EXPECT_NEAR(fine.pose.y, truth.y, 0.015);
  EXPECT_NEAR(fine.pose.theta, truth.theta, 0.003);
}

TEST(InterpolateProbability, MatchesFiniteDifferences) {
  const auto world = test::make_room();
  const ProbabilityGrid grid = map_from(world, {{0.0, 0.0, 0.0}});
  for (const auto& q : {Eigen::Vector2d(7.93, 0.31), Eigen::Vector2d(-1.97, -2.2), Eigen::Vector2d(3.02, 2.5)}) {
    double gx = 0.0, gy = 0.0;
    interpolate_probability(grid, q.x(), q.y(), &gx, &gy);
    const double h = 1e-4;
    const double nx = (static_cast<double>(interpolate_probability(grid, q.x() + h, q.y())) -
                       static_cast<double>(interpolate_probability(grid, q.x() - h, q.y()))) / (2 * h);
    const double ny = (static_cast<double>(interpolate_probability(grid, q.x(), q.y() + h)) -
                       static_cast<double>(interpolate_probability(grid, q.x(), q.y() - h))) / (2 * h);
    EXPECT_NEAR(gx, nx, 1e-2 + 1e-3 * std::abs(nx));
    EXPECT_NEAR(gy, ny, 1e-2 + 1e-3 * std::abs(ny));
  }
}

TEST(FastMatcher, FindsAPlantedLoop) {
  const auto world = test::make_room();
  // The submap was built around the origin; the robot comes back 2.6 m and 25 degrees away from
  // where drift says it is.
  ProbabilityGrid grid = map_from(world, {{-5.0, 0.0, 0.0}, {-4.0, 2.0, 0.5}, {-6.5, -2.0, 1.5}});
  grid.crop_to_known();
  const FastMatcher matcher(grid, 7);
  std::mt19937 rng(11);
  test::ScanOptions o;
  o.noise_m = 0.01;
  const Rigid2 truth{-4.6, 1.2, 0.8};
  const PointCloud points = adaptive_voxel_filter(test::points_of(test::make_scan(world, truth, 0, o, rng)), 100, 0.9f);
  const Rigid2 drifted{-2.5, 2.8, 0.8 - 0.44};
  FastMatchOptions fo;
  fo.linear_window_m = 4.0;
  fo.angular_window_rad = 0.52;
  fo.min_score = 0.55;
  const MatchResult m = matcher.match(drifted, points, fo);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.pose.x, truth.x, 0.06);
  EXPECT_NEAR(m.pose.y, truth.y, 0.06);
  EXPECT_NEAR(m.pose.theta, truth.theta, 0.02);
  EXPECT_GT(m.score, 0.55);

  // Branch and bound returns the exhaustive optimum (same window, same discretisation).
  CorrelativeOptions co;
  co.linear_window_m = 0.3;
  co.angular_window_rad = 0.05;
  co.translation_cost = 0.0;
  co.rotation_cost = 0.0;
  const MatchResult exhaustive = correlative_match(grid, m.pose, points, co);
  EXPECT_NEAR(exhaustive.score, m.score, 2e-3);

  // Nothing there: a scan from another world does not close a loop.
  std::vector<test::Segment> elsewhere = {{{-30, -1}, {30, -1}}, {{-30, 1.5}, {30, 1.5}}};
  const PointCloud corridor = test::points_of(test::make_scan(elsewhere, {0, 0, 0}, 0, {}, rng));
  EXPECT_FALSE(matcher.match(drifted, adaptive_voxel_filter(corridor, 100, 0.9f), fo).ok);
}

TEST(FastMatcher, LevelsCoverOnlyTheObservedCells) {
  // The same observed cells in a grid grown far beyond them (as a young submap grows by doubling):
  // the levels cover the observed box only, so they take the same memory and match the same.
  const auto world = test::make_room();
  ProbabilityGrid grid = map_from(world, {{0.0, 0.0, 0.0}, {-4.0, 0.0, 0.3}});
  grid.crop_to_known();
  ProbabilityGrid grown = grid;
  grown.grow_to_include({40.0f, -35.0f});
  ASSERT_GT(static_cast<std::size_t>(grown.width()) * static_cast<std::size_t>(grown.height()), 8 * grid.values().size());
  std::mt19937 rng(4);
  test::ScanOptions o;
  o.noise_m = 0.01;
  const PointCloud points = test::points_of(test::make_scan(world, {0.7, 0.4, 0.2}, 0, o, rng));
  FastMatchOptions fo;
  fo.linear_window_m = 1.5;
  fo.angular_window_rad = 0.4;
  fo.translation_cost = 0.5;
  for (const float floor : {kMinProbability, 0.5f}) {
    fo.min_score = static_cast<double>(floor) + 0.02;
    const FastMatcher a(grid, 6, floor), b(grown, 6, floor);
    EXPECT_EQ(a.memory_bytes(), b.memory_bytes());
    EXPECT_LT(b.memory_bytes(), 2 * 6 * grid.values().size());
    const MatchResult ma = a.match({0.5, 0.5, 0.1}, points, fo), mb = b.match({0.5, 0.5, 0.1}, points, fo);
    ASSERT_TRUE(ma.ok);
    ASSERT_TRUE(mb.ok);
    EXPECT_EQ(ma.pose.x, mb.pose.x);
    EXPECT_EQ(ma.pose.y, mb.pose.y);
    EXPECT_EQ(ma.pose.theta, mb.pose.theta);
    EXPECT_EQ(ma.score, mb.score);
    EXPECT_NEAR(ma.pose.x, 0.7, 0.05);
    EXPECT_NEAR(ma.pose.y, 0.4, 0.05);
  }
  // Never-observed cells scoring above 0 (unknown 0.5 over a floor of 0.1): the whole grid.
  EXPECT_GT(FastMatcher(grown, 6, kMinProbability, 0.5f).memory_bytes(), 6 * grid.values().size());
}

TEST(FastMatcher, FullSearchFindsThePoseWithoutAGuess) {
  const auto world = test::make_room();
  ProbabilityGrid grid = map_from(world, {{-5.0, 0.0, 0.0}, {-4.0, 2.0, 0.5}});
  grid.crop_to_known();
  const FastMatcher matcher(grid, 7);
  std::mt19937 rng(5);
  const Rigid2 truth{-4.5, 0.7, -2.0};
  const PointCloud points = adaptive_voxel_filter(test::points_of(test::make_scan(world, truth, 0, {}, rng)), 100, 0.9f);
  const MatchResult m = matcher.match_full(points, 0.5);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.pose.x, truth.x, 0.06);
  EXPECT_NEAR(m.pose.y, truth.y, 0.06);
  EXPECT_NEAR(normalize_angle(m.pose.theta - truth.theta), 0.0, 0.02);
}

TEST(FastMatcher, PriorOnTheOffsetMatchesTheExhaustiveSearch) {
  // The local search: branch and bound with a prior on the offset from the prediction returns the
  // optimum of the exhaustive, equally weighted search (the bound of a block uses its nearest offset).
  const auto world = test::make_room();
  const ProbabilityGrid grid = map_from(world, {{0.0, 0.0, 0.0}, {-4.0, 0.0, 0.3}});
  const FastMatcher matcher(grid, 5);
  std::mt19937 rng(11);
  const Rigid2 truth{0.12, -0.31, 0.09};
  const PointCloud points = adaptive_voxel_filter(test::points_of(test::make_scan(world, truth, 0, {}, rng)), 200, 0.5f);
  const Rigid2 prediction{0.1, 0.1, 0.0};  // 0.4 m and 5 degrees off: outside a narrow window
  FastMatchOptions fo;
  fo.linear_window_m = 0.8;
  fo.angular_window_rad = 0.2;
  fo.min_angular_step_rad = 0.0044;
  fo.translation_cost = 1.0;
  fo.rotation_cost = 1.0;
  fo.min_score = kMinProbability;
  const MatchResult m = matcher.match(prediction, points, fo);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.pose.x, truth.x, 0.06);
  EXPECT_NEAR(m.pose.y, truth.y, 0.06);
  EXPECT_NEAR(m.pose.theta, truth.theta, 0.01);
  CorrelativeOptions co;
  co.linear_window_m = fo.linear_window_m;
  co.angular_window_rad = fo.angular_window_rad;
  co.min_angular_step_rad = fo.min_angular_step_rad;
  co.translation_cost = fo.translation_cost;
  co.rotation_cost = fo.rotation_cost;
  const MatchResult exhaustive = correlative_match(grid, prediction, points, co);
  EXPECT_NEAR(exhaustive.pose.x, m.pose.x, 1e-6);
  EXPECT_NEAR(exhaustive.pose.y, m.pose.y, 1e-6);
  EXPECT_NEAR(exhaustive.pose.theta, m.pose.theta, 1e-6);
}

// A corridor along x between walls at y = -1 and y = 1, in a grid where the walls left of x = 10
// were seen ten times and those right of it twice: the probability along the walls changes with
// how often each cell was seen, as it does ahead of a robot driving along a corridor. With
// `end_x` > 0 the corridor is closed by a wall there.
ProbabilityGrid corridor_grid(double end_x) {
  ProbabilityGrid grid(0.05, {10.0, 0.0});
  const RangeInserter inserter(0.55f, 0.49f);
  for (int seen = 0; seen < 10; ++seen) {
    for (double x0 = 0.0; x0 < 20.0; x0 += 1.0) {
      if (x0 >= 10.0 && seen >= 2) continue;
      PointCloud wall;
      for (double x = x0; x < x0 + 0.999; x += 0.05) {
        wall.emplace_back(static_cast<float>(x + 0.0123), 1.0217f);
        wall.emplace_back(static_cast<float>(x + 0.0123), -0.9783f);
      }
      inserter.insert(Eigen::Vector2f(static_cast<float>(x0 + 0.5), 0.0f), wall, {}, grid);
    }
  }
  if (end_x > 0.0) {
    PointCloud end;
    for (double y = -0.95; y < 0.95; y += 0.05) end.emplace_back(static_cast<float>(end_x), static_cast<float>(y));
    for (int k = 0; k < 5; ++k) inserter.insert(Eigen::Vector2f(15.0f, 0.0f), end, {}, grid);
  }
  return grid;
}

// Scan points (sensor at the origin): both walls from x = -5 to 5, one every 10 cm; with
// `end_x` > 0 also the end wall there.
PointCloud corridor_scan(double end_x) {
  PointCloud points;
  for (double x = -5.0; x <= 5.0; x += 0.1) {
    points.emplace_back(static_cast<float>(x + 0.0123), 1.0217f);
    points.emplace_back(static_cast<float>(x + 0.0123), -0.9783f);
  }
  if (end_x > 0.0)
    for (double y = -0.9; y < 0.9; y += 0.3) points.emplace_back(static_cast<float>(end_x), static_cast<float>(y));
  return points;
}

TEST(SurfaceNormals, AcrossAWallAndNoneAtACornerOrAlone) {
  PointCloud points;
  for (int i = 0; i < 20; ++i) points.emplace_back(0.1f * static_cast<float>(i), 0.5f + 0.05f * static_cast<float>(i));
  for (int i = 0; i < 10; ++i) {  // a corner: two walls at right angles, 5 cm steps
    points.emplace_back(5.0f + 0.05f * static_cast<float>(i), 5.0f);
    points.emplace_back(5.0f, 5.0f + 0.05f * static_cast<float>(i + 1));
  }
  points.emplace_back(-8.0f, -8.0f);  // alone
  const PointCloud at{points[10], {5.0f, 5.0f}, {-8.0f, -8.0f}};
  const PointCloud normals = surface_normals(at, points, 7, 1.0f, 0.05f);
  ASSERT_EQ(normals.size(), 3u);
  const Eigen::Vector2f along = (points[19] - points[0]).normalized();
  EXPECT_NEAR(normals[0].norm(), 1.0f, 1e-5f);
  EXPECT_NEAR(normals[0].dot(along), 0.0f, 1e-4f);
  EXPECT_EQ(normals[1], Eigen::Vector2f::Zero());
  EXPECT_EQ(normals[2], Eigen::Vector2f::Zero());
}

TEST(VoxelFilter, KeepsTheFirstPointPerCellAndNeverANonFiniteOrAbsurdOne) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const PointCloud points{{0.01f, 0.01f}, {nan, 0.0f}, {0.02f, 0.03f}, {0.0f, inf}, {0.3f, 0.0f},
                          {-inf, -inf},   {1e30f, -1e30f}, {-0.01f, 0.0f}, {2e30f, -2e30f}};
  // Cells of 0.1 m: (0,0) first at 0, (3,0) at 4, (-1,0) at 7; the two absurd points share an edge cell.
  EXPECT_EQ(voxel_filter_indices(points, 0.1f), (std::vector<std::size_t>{0, 4, 6, 7}));
  const PointCloud kept = voxel_filter(points, 0.1f);
  ASSERT_EQ(kept.size(), 4u);
  for (const auto& p : kept) EXPECT_TRUE(p.allFinite());
  // The adaptive filter bisects down to cells that keep enough points, finite ones only.
  const PointCloud adaptive = adaptive_voxel_filter(points, 5, 0.5f);
  for (const auto& p : adaptive) EXPECT_TRUE(p.allFinite());
  EXPECT_LE(adaptive.size(), 6u);
}

// A scan of a room from inside: four walls, a pillar, clutter, and bad returns.
PointCloud room_scan(std::mt19937& rng, int beams) {
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  PointCloud points;
  const Eigen::Vector2f origin(1.3f + unit(rng), -0.7f + unit(rng));
  for (int b = 0; b < beams; ++b) {
    const float a = 2.0f * std::numbers::pi_v<float> * static_cast<float>(b) / static_cast<float>(beams);
    const Eigen::Vector2f dir(std::cos(a), std::sin(a));
    // Walls at x = +-6, y = +-4; a pillar of radius 0.4 at (3, 2).
    float range = std::min(std::abs((dir.x() > 0 ? 6.0f : -6.0f) - origin.x()) / std::max(std::abs(dir.x()), 1e-6f),
                           std::abs((dir.y() > 0 ? 4.0f : -4.0f) - origin.y()) / std::max(std::abs(dir.y()), 1e-6f));
    const Eigen::Vector2f to_pillar = Eigen::Vector2f(3.0f, 2.0f) - origin;
    const float along = to_pillar.dot(dir), off2 = to_pillar.squaredNorm() - along * along;
    if (along > 0.0f && off2 < 0.16f) range = std::min(range, along - std::sqrt(0.16f - off2));
    if (unit(rng) < 0.05f) range *= unit(rng);  // clutter
    points.push_back(origin + dir * (range + noise(rng)));
  }
  points.emplace_back(std::numeric_limits<float>::quiet_NaN(), 1.0f);
  points.emplace_back(std::numeric_limits<float>::infinity(), 0.0f);
  points.push_back(points[7]);  // a duplicate: a tie in distance
  return points;
}

TEST(SurfaceNormals, TheBucketGridGivesExactlyWhatComparingEveryPairGives) {
  std::mt19937 rng(7);
  int with_normal = 0, total = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const PointCloud around = room_scan(rng, 360 + 40 * trial);
    PointCloud finite;  // the match points come from finite returns (prepare_scan drops the rest)
    for (const auto& p : around)
      if (p.allFinite()) finite.push_back(p);
    PointCloud at = adaptive_voxel_filter(finite, 150, 0.5f);
    at.emplace_back(100.0f, -100.0f);  // outside the grid
    at.emplace_back(-6.5f, 4.2f);      // just outside it
    at.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0f);
    for (const float radius : {1.0f, 0.3f, 0.02f, 20.0f}) {
      const PointCloud grid = surface_normals(at, around, 7, radius, 0.05f);
      const PointCloud every = surface_normals_exhaustive(at, around, 7, radius, 0.05f);
      ASSERT_EQ(grid.size(), every.size());
      for (std::size_t i = 0; i < grid.size(); ++i) {
        ASSERT_EQ(grid[i], every[i]) << "trial " << trial << " radius " << radius << " point " << i;
        if (radius == 1.0f) {
          ++total;
          with_normal += grid[i] != Eigen::Vector2f::Zero() ? 1 : 0;
        }
      }
    }
  }
  // The comparison means something: most points on the walls have a normal, not all of them.
  EXPECT_GT(with_normal, total / 2);
  EXPECT_LT(with_normal, total);
  EXPECT_TRUE(surface_normals({}, room_scan(rng, 100), 7, 1.0f, 0.05f).empty());
  EXPECT_EQ(surface_normals({{0.0f, 0.0f}}, {}, 7, 1.0f, 0.05f)[0], Eigen::Vector2f::Zero());
}

TEST(ScanMatcher, SurfaceNormalsStopTheCorridorPullTowardsTheMostSeenCells) {
  const ProbabilityGrid grid = corridor_grid(0.0);
  const Rigid2 truth{10.0, 0.0, 0.0};  // the scan straddles the edge between 10x and 2x seen
  const PointCloud points = corridor_scan(0.0);
  const PointCloud normals = surface_normals(points, points, 7, 1.0f, 0.05f);
  const RefineOptions ro;
  const MatchResult plain = refine_match(grid, truth, truth, points, ro);
  const MatchResult across = refine_match(grid, truth, truth, points, ro, &normals);
  // Without normals the scan slides back, towards the cells seen ten times; with them it stays.
  EXPECT_LT(plain.pose.x, truth.x - 0.008);  // 1.3 cm here
  EXPECT_NEAR(across.pose.x, truth.x, 0.002);
  EXPECT_NEAR(across.pose.y, truth.y, 0.005);
  EXPECT_NEAR(across.pose.theta, truth.theta, 0.002);
}

TEST(ScanMatcher, FreeDirectionFloorHoldsTheCorridorNearThePrior) {
  // The grid's end wall is 0.15 m beyond where the scan sees it: only those few points say
  // anything along the corridor, and they pull the match forward.
  const ProbabilityGrid grid = corridor_grid(15.15);
  const Rigid2 truth{10.0, 0.0, 0.0};
  const PointCloud points = corridor_scan(5.0);
  const PointCloud normals = surface_normals(points, points, 7, 1.0f, 0.05f);
  RefineOptions ro;
  const Rigid2 start{10.1, 0.0, 0.0};
  const MatchResult free = refine_match(grid, truth, start, points, ro, &normals);
  ro.free_direction_floor = 0.1;
  const MatchResult floored = refine_match(grid, truth, start, points, ro, &normals);
  EXPECT_GT(free.pose.x - truth.x, 0.08);
  EXPECT_LT(floored.pose.x - truth.x, free.pose.x - truth.x - 0.02);  // here 0.059 m against 0.092 m
  EXPECT_NEAR(floored.pose.y, truth.y, 0.005);
}

TEST(ScanMatcher, NormalBalanceLetsTheEndWallMoveTheMatchAlongTheCorridor) {
  // The sensor drove 6 cm on but the prediction (the prior) says it stood still, as after a stop
  // (ACES at 1151 s). Only the end wall's 6 of 208 points say it moved, against the prior's pull
  // (here twice the default weight: the correlative search's translation cost adds its own pull in
  // the tracker). Weighted by n^T M^-1 n / 2 (capped at 5) they carry as much information along the
  // corridor as the two walls carry across it.
  const ProbabilityGrid grid = corridor_grid(15.06);
  const Rigid2 prior{10.0, 0.0, 0.0};
  const double moved_x = 10.06;
  const PointCloud points = corridor_scan(5.0);
  const PointCloud normals = surface_normals(points, points, 7, 1.0f, 0.05f);
  RefineOptions ro;
  ro.translation_weight = 2.0;
  const MatchResult plain = refine_match(grid, prior, prior, points, ro, &normals);
  ro.normal_balance_max = 5.0;
  const MatchResult balanced = refine_match(grid, prior, prior, points, ro, &normals);
  std::printf("along the corridor: %.4f m short with the balance, %.4f m without\n", moved_x - balanced.pose.x,
              moved_x - plain.pose.x);
  EXPECT_GT(moved_x - plain.pose.x, 0.025);  // 0.035 m here
  EXPECT_LT(std::abs(moved_x - balanced.pose.x), 0.5 * (moved_x - plain.pose.x));  // 0.011 m
  EXPECT_NEAR(balanced.pose.y, prior.y, 0.005);
  EXPECT_NEAR(balanced.pose.theta, prior.theta, 0.002);
  // The score is still the plain mean probability: the balance weights the cost only.
  double sum = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector2d w = balanced.pose * p.cast<double>();
    sum += static_cast<double>(interpolate_probability(grid, w.x(), w.y()));
  }
  EXPECT_NEAR(balanced.score, sum / static_cast<double>(points.size()), 1e-9);
  // Without an end wall every normal faces across: nothing to balance, the same match to the bit.
  const PointCloud open = corridor_scan(0.0);
  const PointCloud open_normals = surface_normals(open, open, 7, 1.0f, 0.05f);
  const MatchResult open_balanced = refine_match(grid, prior, {10.05, 0.02, 0.01}, open, ro, &open_normals);
  ro.normal_balance_max = 0.0;
  const MatchResult open_plain = refine_match(grid, prior, {10.05, 0.02, 0.01}, open, ro, &open_normals);
  EXPECT_EQ(open_balanced.pose.x, open_plain.pose.x);
  EXPECT_EQ(open_balanced.pose.y, open_plain.pose.y);
  EXPECT_EQ(open_balanced.pose.theta, open_plain.pose.theta);
}

TEST(ScanMatcher, ReportsTheCorridorsWeakDirectionInItsInformation) {
  // Two walls along x: with normals the points say nothing along the corridor; an end wall adds a
  // little. The information excludes the prior, and the correlative search reports none.
  const Rigid2 truth{10.0, 0.0, 0.0};
  const ProbabilityGrid open_grid = corridor_grid(0.0);
  const PointCloud open = corridor_scan(0.0);
  const PointCloud open_normals = surface_normals(open, open, 7, 1.0f, 0.05f);
  RefineOptions ro;
  const MatchResult walls = refine_match(open_grid, truth, truth, open, ro, &open_normals);
  EXPECT_GT(walls.information_yy, 0.0);
  EXPECT_LT(walls.information_xx, 1e-3 * walls.information_yy);
  ro.translation_weight = 5.0;  // the prior is not in it
  const MatchResult stiffer = refine_match(open_grid, truth, truth, open, ro, &open_normals);
  // (the prior would add 25 - 1 = 24 here; the pose moves a little, so does the information)
  EXPECT_NEAR(stiffer.information_yy, walls.information_yy, 0.05 * walls.information_yy);
  ro.translation_weight = 1.0;
  const ProbabilityGrid ended_grid = corridor_grid(15.0);
  const PointCloud ended = corridor_scan(5.0);
  const PointCloud ended_normals = surface_normals(ended, ended, 7, 1.0f, 0.05f);
  const MatchResult end_wall = refine_match(ended_grid, truth, truth, ended, ro, &ended_normals);
  std::printf("information along / across the corridor: %.3g / %.3g without an end wall, %.3g / %.3g with one\n",
              walls.information_xx, walls.information_yy, end_wall.information_xx, end_wall.information_yy);
  EXPECT_GT(end_wall.information_xx, 10.0 * std::max(walls.information_xx, 1e-9));
  EXPECT_LT(end_wall.information_xx, 0.5 * end_wall.information_yy);
  CorrelativeOptions co;
  co.angular_window_rad = 0.05;
  const MatchResult coarse = correlative_match(open_grid, truth, open, co);
  EXPECT_EQ(coarse.information_xx, 0.0);
  EXPECT_EQ(coarse.information_yy, 0.0);
}

TEST(FillSurfaces, FillsBetweenReturnsOnOneLineOnly) {
  // A wall along y = 1 seen from the origin: the returns spread as the wall turns away.
  PointCloud wall;
  for (const double x : {0.5, 1.0, 1.6, 2.4, 3.4, 4.8}) wall.emplace_back(static_cast<float>(x), 1.0f);
  const PointCloud fill = fill_surfaces(wall, 2.0f, 0.05f, 0.025f);
  // Only between returns with a neighbour on either side: 1.0-1.6, 1.6-2.4, 2.4-3.4.
  ASSERT_FALSE(fill.empty());
  float lo = 1e9f, hi = -1e9f;
  for (const auto& p : fill) {
    EXPECT_NEAR(p.y(), 1.0f, 1e-5f);
    lo = std::min(lo, p.x());
    hi = std::max(hi, p.x());
  }
  EXPECT_NEAR(lo, 1.025f, 1e-4f);
  EXPECT_GT(hi, 3.35f);
  EXPECT_LT(hi, 3.4f);
  EXPECT_NEAR(static_cast<double>(fill.size()), 23.0 + 31.0 + 39.0, 3.0);  // every 2.5 cm
  // A step back in depth (a doorway, another wall behind) is not a surface.
  PointCloud step = wall;
  step[3] = {2.4f, 3.0f};
  for (const auto& p : fill_surfaces(step, 2.0f, 0.05f, 0.025f)) EXPECT_LT(p.x(), 1.6f);
  // Nor are returns farther apart than the largest gap.
  EXPECT_TRUE(fill_surfaces(wall, 0.7f, 0.05f, 0.025f).empty());
  // Nor returns whose beams had others between them that saw nothing (a doorway out of range): a
  // wall 2 m ahead seen by beams 1 deg apart, two beams missing between x = 0 and 0.1.
  PointCloud beams;
  for (int i = -10; i <= 10; ++i) {
    if (i == 1 || i == 2) continue;
    const double a = static_cast<double>(i) * std::numbers::pi / 180.0;
    beams.emplace_back(static_cast<float>(2.0 * std::tan(a)), 2.0f);
  }
  const PointCloud beam_fill = fill_surfaces(beams, 2.0f, 0.05f, 0.01f);
  EXPECT_FALSE(beam_fill.empty());
  for (const auto& p : beam_fill) EXPECT_FALSE(p.x() > 0.01f && p.x() < 0.1f) << p.x();
}

TEST(DropGrazing, LeavesOutAWallSeenAtASlantAndKeepsTheRest) {
  PointCloud scan;
  for (int i = 0; i < 10; ++i) {  // a wall 1 m to the left, from 0.5 to 14 m ahead, spaced like beams
    const double x = 0.5 * std::pow(1.45, i);
    scan.emplace_back(static_cast<float>(x), 1.0f);
  }
  for (int i = 0; i < 20; ++i) scan.emplace_back(15.0f, 1.0f - 0.1f * static_cast<float>(i));  // end wall, faced
  const PointCloud kept = drop_grazing(scan, 1.31f, 0.05f);  // 75 deg
  int wall_kept = 0, end_kept = 0;
  for (const auto& p : kept) (p.x() < 14.9f ? wall_kept : end_kept)++;
  // The wall is seen at more than 75 deg beyond 1 / tan(15 deg) = 3.7 m: the returns from 4.7 m
  // on go, and so does the one at 3.2 m, which ends a slanted line with the two after it.
  EXPECT_EQ(wall_kept, 6);
  EXPECT_EQ(end_kept, 19);  // the end wall's first return continues the wall's line: a corner spot
}

TEST(RangeInserter, SurfacePointsAreHitsThatTheRaysDoNotClear) {
  ProbabilityGrid grid(0.05, {2.0, 0.0});
  const RangeInserter inserter(0.55f, 0.49f);
  const PointCloud returns{{1.0f, 1.0f}, {3.0f, 1.0f}};
  const PointCloud surface{{2.0f, 1.0f}};
  inserter.insert({0.0f, 0.0f}, returns, {}, grid, surface);
  const Eigen::Array2i c = grid.cell_of(surface[0]);
  EXPECT_GT(grid.probability(c.x(), c.y()), 0.5f);
  const Eigen::Array2i free = grid.cell_of(Eigen::Vector2f(1.5f, 0.5f));
  EXPECT_LT(grid.probability(free.x(), free.y()), 0.5f);
}

TEST(ScanMatcher, ACorridorMapOfFilledWallsScoresTheMovedPoseAboveTheRestingOne) {
  // A corridor mapped from where the sensor stood (beams 1 deg apart): its walls are hit in spots,
  // and a scan matches its own spot pattern best where it laid it, so a moving sensor seems to stand
  // still. Filled walls and no grazing returns score the pose it moved to (0.12 m on) higher.
  std::vector<test::Segment> world;
  world.push_back({{-2.0, -1.0}, {20.0, -1.0}});
  world.push_back({{-2.0, 1.0}, {20.0, 1.0}});
  world.push_back({{20.0, -1.0}, {20.0, 1.0}});
  test::off_cell_edges(world);
  test::ScanOptions o;
  o.beams = 180;
  o.fov_rad = std::numbers::pi;
  o.range_max_m = 50.0f;
  std::mt19937 rng(7);
  const PointCloud rest = test::points_of(test::make_scan(world, {0.0, 0.0, 0.0}, 0, o, rng));
  const PointCloud moved = test::points_of(test::make_scan(world, {0.12, 0.0, 0.0}, 0, o, rng));
  const RangeInserter inserter(0.55f, 0.49f);
  ProbabilityGrid spots(0.05, {0.0, 0.0}), walls(0.05, {0.0, 0.0});
  for (int k = 0; k < 10; ++k) {
    inserter.insert({0.0f, 0.0f}, rest, {}, spots);
    inserter.insert({0.0f, 0.0f}, rest, {}, walls, fill_surfaces(rest, 2.0f, 0.05f, 0.025f));
  }
  const auto mean_at = [](const ProbabilityGrid& grid, const PointCloud& points, double x) {
    double sum = 0.0;
    for (const auto& p : points)
      sum += static_cast<double>(interpolate_probability(grid, static_cast<double>(p.x()) + x, static_cast<double>(p.y())));
    return sum / static_cast<double>(points.size());
  };
  // The scan from 0.12 m on, placed where the sensor stood (it has not moved) and where it is: the
  // spots favour standing by 0.18; filled walls without the grazing returns by 0.0001 (what is
  // left: the end wall's few returns gain what the returns beside the sensor lose).
  const double spot_pull = mean_at(spots, moved, 0.0) - mean_at(spots, moved, 0.12);
  const PointCloud kept = drop_grazing(moved, 1.31f, 0.05f);
  const double wall_pull = mean_at(walls, kept, 0.0) - mean_at(walls, kept, 0.12);
  EXPECT_GT(spot_pull, 0.1);
  EXPECT_LT(wall_pull, 0.1 * spot_pull);
}

}  // namespace
}  // namespace flydar::slam
