// Motion de-skew: the SE(2) exponential and logarithm agree, and a scan measured while moving,
// de-skewed with its velocity, matches a map of the room at its end pose where the skewed scan
// does not.
#include "flydar/slam/deskew.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>

#include "flydar/slam/point_filter.hpp"
#include "flydar/slam/refine_matcher.hpp"
#include "test_world.hpp"

namespace flydar::slam {
namespace {

using test::wall_distance_m;

TEST(Deskew, TwistMotionAndTwistBetweenAreInverse) {
  const Rigid2 from{1.0, -2.0, 0.7};
  for (const Twist2& twist : {Twist2{0.8, -0.3, 1.5}, Twist2{0.5, 0.0, 0.0}, Twist2{0.0, 0.0, -2.0}}) {
    const Rigid2 to = from * twist_motion(twist, 0.4);
    const Twist2 back = twist_between(from, to, 0.4);
    EXPECT_NEAR(back.vx_m_s, twist.vx_m_s, 1e-9);
    EXPECT_NEAR(back.vy_m_s, twist.vy_m_s, 1e-9);
    EXPECT_NEAR(back.omega_rad_s, twist.omega_rad_s, 1e-9);
  }
  // Turning on the spot at 1 rad/s for pi/2 s: a quarter turn, no translation; driving forward
  // while turning: an arc of radius v / omega.
  const Rigid2 quarter = twist_motion({0.0, 0.0, 1.0}, std::numbers::pi / 2.0);
  EXPECT_NEAR(quarter.norm(), 0.0, 1e-12);
  EXPECT_NEAR(quarter.theta, std::numbers::pi / 2.0, 1e-12);
  const Rigid2 arc = twist_motion({2.0, 0.0, 1.0}, std::numbers::pi);
  EXPECT_NEAR(arc.x, 0.0, 1e-9);
  EXPECT_NEAR(arc.y, 4.0, 1e-9);  // half a circle of radius 2
}

TEST(Deskew, MovingScanDeskewedMatchesTheMapWhereTheSkewedOneMisses) {
  const auto world = test::make_room();
  std::vector<Rigid2> map_poses;
  for (int i = 0; i < 25; ++i) map_poses.push_back({-0.5 + 0.25 * (i % 5), -0.2 + 0.25 * (i / 5), 0.05 * i});
  const ProbabilityGrid grid = test::map_from(world, map_poses);
  const Rigid2 end_pose{0.63, 0.41, 0.12};
  const Twist2 twist{0.6, 0.25, 0.4};  // 0.65 m/s and 23 deg/s over one 0.17 s revolution
  std::mt19937 rng(5);
  test::ScanOptions o;
  o.beams = 400;
  o.noise_m = 0.005;
  const Scan scan = test::make_moving_scan(world, end_pose, twist, 0.17, 0, o, rng);
  RangeData skewed;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (scan.ranges_m[i] >= scan.range_max_m) continue;
    skewed.returns.emplace_back(scan.ranges_m[i] * std::cos(scan.angles_rad[i]), scan.ranges_m[i] * std::sin(scan.angles_rad[i]));
    skewed.return_times_s.push_back(scan.time_offsets_s[i]);
  }
  ASSERT_GT(skewed.returns.size(), 300u);
  const RangeData deskewed = deskew(skewed, twist);
  EXPECT_TRUE(deskewed.return_times_s.empty());
  ASSERT_EQ(deskewed.returns.size(), skewed.returns.size());

  // Geometry: the points, placed with the end pose, on the walls (range noise 5 mm).
  const auto mean_wall_distance_m = [&](const PointCloud& points) {
    double sum = 0.0;
    for (const auto& p : points) sum += wall_distance_m(world, end_pose * p.cast<double>());
    return sum / static_cast<double>(points.size());
  };
  const double skewed_wall = mean_wall_distance_m(skewed.returns), deskewed_wall = mean_wall_distance_m(deskewed.returns);

  // Matching: where the refinement puts each cloud in a map of the room, against a static scan
  // taken at the end pose (the map's own bias cancels in the difference).
  RefineOptions ro;
  ro.translation_weight = 0.0;  // no pull towards the start: where the points fit best
  ro.rotation_weight = 0.0;
  const auto match = [&](const PointCloud& points) {
    return refine_match(grid, end_pose, end_pose, adaptive_voxel_filter(points, 200, 0.5f), ro).pose;
  };
  const Rigid2 reference = match(test::points_of(test::make_scan(world, end_pose, 0, o, rng)));
  const Rigid2 skewed_match = reference.inverse() * match(skewed.returns);
  const Rigid2 deskewed_match = reference.inverse() * match(deskewed.returns);
  std::printf("mean distance to the walls: skewed %.4f m, de-skewed %.4f m; match against the static scan's: "
              "skewed %.4f m %.3f deg, de-skewed %.4f m %.3f deg\n",
              skewed_wall, deskewed_wall, skewed_match.norm(), skewed_match.theta * 180.0 / std::numbers::pi,
              deskewed_match.norm(), deskewed_match.theta * 180.0 / std::numbers::pi);
  EXPECT_LT(deskewed_wall, 0.006);
  EXPECT_GT(skewed_wall, 0.03);
  EXPECT_LT(deskewed_match.norm(), 0.005);
  EXPECT_LT(std::abs(deskewed_match.theta), 0.002);
  EXPECT_GT(skewed_match.norm(), 0.015);

  // Without times nothing moves.
  RangeData instantaneous = skewed;
  instantaneous.return_times_s.clear();
  EXPECT_EQ(deskew(instantaneous, twist).returns, instantaneous.returns);
}

}  // namespace
}  // namespace flydar::slam
