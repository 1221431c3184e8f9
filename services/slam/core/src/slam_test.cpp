// End to end on a simulated room (ray-cast scans, Flydar-like non-uniform angles, noise), bad input
// rejection with counters, and the shipped configuration.
#include "flydar/slam/slam.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <utility>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/slam/deskew.hpp"
#include "flydar/slam/local_tracker.hpp"

#include "test_world.hpp"

namespace flydar::slam {
namespace {

// Two laps around the inner wall of the room, then a crossing: loops to close.
std::vector<Rigid2> survey_path(double step_m) {
  const std::vector<Eigen::Vector2d> waypoints = {{-5, -3}, {0, -3.5}, {6, -1}, {6, 3.5}, {0, 3.5},
                                                  {-5, 3.5}, {-6.5, 0}, {-5, -3}};
  std::vector<Rigid2> path;
  for (int lap = 0; lap < 2; ++lap) {
    for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
      const Eigen::Vector2d a = waypoints[i], b = waypoints[i + 1];
      const int n = static_cast<int>(std::ceil((b - a).norm() / step_m));
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / n);
        // Scans in a north-aligned frame, as Flydar's assembler makes them: the yaw only wobbles.
        path.push_back({p.x(), p.y(), 0.2 * std::sin(0.05 * static_cast<double>(path.size()))});
      }
    }
  }
  return path;
}

struct RoomRun {
  std::vector<Rigid2> truth;  // relative to the first pose, which defines the map frame
  std::vector<TrajectoryPose> trajectory;
  SlamCounters counters;
  std::uint64_t matcher_builds = 0;
  OccupancyMap map;
  std::vector<LoopClosureRecord> loops;
  std::vector<Rigid2> loop_residuals;  // after the final optimisation
  std::vector<std::vector<int>> submap_nodes;
};

// Scans along the survey path at 5.8 Hz. `moving`: each scan is measured over its 172 ms while the
// sensor moves from the previous pose to its own (time offsets given), after 5 scans at rest.
struct RoomOptions {
  double loop_matcher_cache_mb = SlamConfig{}.loop_matcher_cache_mb;
  bool moving = false;
  bool deskew = true;
  int velocity_median_scans = SlamConfig{}.velocity_median_scans;
  double loop_prune_residual_m = SlamConfig{}.loop_prune_residual_m;
};

RoomRun run_room(const RoomOptions& options) {
  const auto world = test::make_room();
  auto path = survey_path(0.1);
  if (options.moving) path.insert(path.begin(), 5, path.front());
  std::mt19937 rng(42);
  test::ScanOptions o;
  o.beams = 400;
  o.non_uniform = !options.moving;
  o.noise_m = 0.01;
  SlamConfig config;
  config.scans_per_submap = 40;
  config.optimize_every_n_nodes = 40;
  config.loop_matcher_cache_mb = options.loop_matcher_cache_mb;
  config.deskew = options.deskew;
  config.velocity_median_scans = options.velocity_median_scans;
  config.loop_prune_residual_m = options.loop_prune_residual_m;
  Slam slam(config);
  constexpr std::int64_t kPeriodNs = 172'000'000;  // 5.8 Hz
  std::int64_t t = 1'000'000'000;
  RoomRun run;
  const Rigid2 origin = path.front();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Rigid2& pose = path[i];
    const Twist2 twist = i > 0 ? twist_between(path[i - 1], pose, ns_to_s(kPeriodNs)) : Twist2{};
    const Scan s = options.moving ? test::make_moving_scan(world, pose, twist, ns_to_s(kPeriodNs), t, o, rng)
                                  : test::make_scan(world, pose, t, o, rng);
    t += kPeriodNs;
    const ScanResult r = slam.add_scan(s);
    EXPECT_TRUE(r.accepted) << r.reject_reason;
    run.truth.push_back(origin.inverse() * pose);
  }
  slam.finish();
  run.trajectory = slam.trajectory();
  run.counters = slam.counters();
  run.matcher_builds = slam.graph().stats().matcher_builds;
  run.map = slam.map();
  run.loops = slam.graph().loop_closures();
  for (const auto& loop : run.loops) run.loop_residuals.push_back(slam.graph().loop_residual(loop));
  for (const auto& submap : slam.graph().submaps()) run.submap_nodes.push_back(submap.nodes);
  return run;
}

// Position error against the truth at each scan's stamp: RMS and max.
std::pair<double, double> position_error(const RoomRun& run) {
  EXPECT_EQ(run.trajectory.size(), run.truth.size());
  double ss = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < std::min(run.truth.size(), run.trajectory.size()); ++i) {
    const double e = (run.trajectory[i].pose.translation() - run.truth[i].translation()).norm();
    ss += e * e;
    worst = std::max(worst, e);
  }
  return {std::sqrt(ss / static_cast<double>(run.truth.size())), worst};
}

TEST(Slam, MapsASimulatedRoomWithNonUniformScans) {
  const RoomRun run = run_room({});
  const auto [rms, worst] = position_error(run);
  std::printf("simulated room: %zu scans, position error RMS %.4f m, max %.4f m\n", run.truth.size(), rms, worst);
  EXPECT_LT(rms, 0.05);   // the simulated-flight goal
  EXPECT_LT(worst, 0.25);
  EXPECT_GT(run.counters.loop_closures, 0u);
  EXPECT_GT(run.counters.submaps, 2u);
  EXPECT_GT(run.map.width, 300);  // 16 m at 5 cm
  EXPECT_LT(run.map.width, 400);
}

TEST(Slam, RecordsEachLoopClosureWithItsResidualAfterTheOptimisation) {
  const RoomRun run = run_room({});
  ASSERT_EQ(run.loops.size(), run.counters.loop_closures);
  ASSERT_GT(run.loops.size(), 10u);
  std::vector<double> residual_m;
  for (std::size_t i = 0; i < run.loops.size(); ++i) {
    const LoopClosureRecord& loop = run.loops[i];
    ASSERT_GE(loop.submap, 0);
    ASSERT_LT(static_cast<std::size_t>(loop.submap), run.submap_nodes.size());
    // A loop closure is between a node and a submap it was not inserted into.
    const auto& own = run.submap_nodes[static_cast<std::size_t>(loop.submap)];
    EXPECT_FALSE(std::binary_search(own.begin(), own.end(), loop.node));
    EXPECT_GE(loop.score, loop.wide ? SlamConfig{}.loop_wide_min_score : SlamConfig{}.loop_min_score);
    residual_m.push_back(run.loop_residuals[i].norm());
  }
  // Nearly all of the simulated room's closures are right, and the optimised graph agrees with them
  // to the centimetre: the residual is each closure against its node's final estimate (measured
  // max 4 mm; a wrong closure the others outvoted would keep metres, and be dropped by
  // loop_prune_residual_m).
  std::sort(residual_m.begin(), residual_m.end());
  const double median = residual_m[residual_m.size() / 2];
  const double p95 = residual_m[residual_m.size() * 95 / 100];
  std::printf("simulated room: %zu loop closures, residual median %.4f m, p95 %.4f m, max %.4f m\n",
              residual_m.size(), median, p95, residual_m.back());
  EXPECT_LT(median, 0.005);
  EXPECT_LT(p95, 0.02);
}

// The closures that the final optimisation leaves more than loop_prune_residual_m off are dropped,
// exactly those, and the graph is solved again without them. The simulated room's closures all
// end within 5 mm (RecordsEachLoopClosure...), so the bound here is 2 mm, to drop some of them.
TEST(Slam, DropsTheLoopClosuresTheOptimisedGraphOutvoted) {
  const double max_m = 0.002;
  RoomOptions prune;
  prune.loop_prune_residual_m = max_m;
  const RoomRun pruned = run_room(prune);
  RoomOptions keep;
  keep.loop_prune_residual_m = 0.0;
  const RoomRun kept = run_room(keep);
  ASSERT_EQ(pruned.loops.size(), kept.loops.size());
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < kept.loops.size(); ++i) {
    EXPECT_FALSE(kept.loops[i].dropped);
    // The first final optimisation is the same in both runs: its residuals decide.
    EXPECT_EQ(pruned.loops[i].dropped, kept.loop_residuals[i].norm() > max_m) << i;
    dropped += pruned.loops[i].dropped;
  }
  EXPECT_GE(dropped, 1u);
  EXPECT_EQ(pruned.counters.loops_dropped, dropped);
  EXPECT_EQ(kept.counters.loops_dropped, 0u);
  EXPECT_LT(dropped, kept.loops.size());
  EXPECT_EQ(pruned.counters.optimizations, kept.counters.optimizations + 1);
  const auto [rms_pruned, worst_pruned] = position_error(pruned);
  const auto [rms_kept, worst_kept] = position_error(kept);
  EXPECT_LE(rms_pruned, rms_kept + 0.002);
  std::printf("simulated room: %zu of %zu closures dropped; position RMS %.4f m (max %.4f) against %.4f (%.4f) with "
              "every closure\n",
              dropped, kept.loops.size(), rms_pruned, worst_pruned, rms_kept, worst_kept);
}

TEST(Slam, MapTooLargeForMapMaxCellsIsDrawnCoarser) {
  // The first 60 scans of the survey (they see the whole room), mapped with the default cap and with
  // a fifth of the cells the default map needs.
  const auto map_of = [](double max_cells) {
    SlamConfig config;
    if (max_cells > 0.0) config.map_max_cells = max_cells;
    Slam slam(config);
    const auto world = test::make_room();
    const auto path = survey_path(0.1);
    std::mt19937 rng(3);
    std::int64_t t = 1'000'000'000;
    for (std::size_t i = 0; i < 60; ++i, t += 172'000'000) {
      EXPECT_TRUE(slam.add_scan(test::make_scan(world, path[i], t, {}, rng)).accepted);
    }
    return slam.map();
  };
  const OccupancyMap fine = map_of(0.0);
  const double full_cells = static_cast<double>(fine.width) * fine.height;
  const double cap = full_cells / 5.0;
  const OccupancyMap coarse = map_of(cap);
  EXPECT_NEAR(fine.resolution_m, SlamConfig{}.resolution_m, 1e-12);
  EXPECT_LE(static_cast<double>(coarse.width) * coarse.height, cap);
  // A fifth of the cells: every third cell edge (a factor of 2 leaves a quarter plus the margins).
  EXPECT_NEAR(coarse.resolution_m, 3 * SlamConfig{}.resolution_m, 1e-12);
  // The same room: walls in the coarse map, about as wide in metres.
  int occupied = 0;
  for (auto v : coarse.data) occupied += v > 65;
  EXPECT_GT(occupied, 50);
  EXPECT_NEAR(coarse.width * coarse.resolution_m, fine.width * fine.resolution_m, 0.5);
}

TEST(Slam, BoundedLoopMatcherCacheRebuildsAndGivesTheSameResult) {
  // Cache of 0 MB: only the grids in use are kept, every other search rebuilds them. The result
  // must be identical (the grids are a pure function of the finished submap).
  const RoomRun big = run_room({.loop_matcher_cache_mb = 1000.0}), tiny = run_room({.loop_matcher_cache_mb = 0.0});
  EXPECT_GT(tiny.matcher_builds, big.matcher_builds);
  EXPECT_LE(big.matcher_builds, big.counters.submaps);
  ASSERT_EQ(big.trajectory.size(), tiny.trajectory.size());
  for (std::size_t i = 0; i < big.trajectory.size(); ++i) {
    EXPECT_EQ(big.trajectory[i].pose.x, tiny.trajectory[i].pose.x);
    EXPECT_EQ(big.trajectory[i].pose.y, tiny.trajectory[i].pose.y);
  }
  EXPECT_EQ(big.counters.loop_closures, tiny.counters.loop_closures);
}

TEST(Slam, DeskewsScansMeasuredWhileMoving) {
  // 0.58 m/s: half a revolution is 5 cm of motion, which the skewed scans carry as a lag.
  const RoomRun skewed = run_room({.moving = true, .deskew = false}), deskewed = run_room({.moving = true});
  const auto [skewed_rms, skewed_max] = position_error(skewed);
  const auto [deskewed_rms, deskewed_max] = position_error(deskewed);
  std::printf("moving scans: position error RMS / max, skewed %.4f / %.4f m, de-skewed %.4f / %.4f m\n", skewed_rms,
              skewed_max, deskewed_rms, deskewed_max);
  EXPECT_EQ(deskewed.counters.scans_accepted, deskewed.truth.size());
  // Measured: skewed 0.107 m, de-skewed 0.017 m (round 17; before local_unknown_young_scans, whose first
  // submap of the 5 scans at rest held the start back: 0.177 / 0.042 m; the path turns on the spot
  // at its waypoints, where the velocity of the last scans is wrong).
  EXPECT_GT(skewed_rms, 0.05);
  EXPECT_LT(deskewed_rms, 0.03);
  EXPECT_LT(deskewed_rms, skewed_rms / 3.0);
}

Scan simple_scan(std::int64_t stamp_ns) {
  static const auto world = test::make_room();
  std::mt19937 rng(1);
  return test::make_scan(world, {0.0, 0.0, 0.0}, stamp_ns, {}, rng);
}

TEST(Slam, RejectsBadInputWithCounters) {
  Slam slam;
  EXPECT_TRUE(slam.add_scan(simple_scan(1'000'000'000)).accepted);

  Scan empty;
  empty.stamp_ns = 2'000'000'000;
  EXPECT_EQ(slam.add_scan(empty).reject_reason, "empty");

  Scan malformed = simple_scan(2'100'000'000);
  malformed.angles_rad.pop_back();
  EXPECT_EQ(slam.add_scan(malformed).reject_reason, "malformed");

  EXPECT_EQ(slam.add_scan(simple_scan(500'000'000)).reject_reason, "time_not_increasing");
  EXPECT_EQ(slam.add_scan(simple_scan(1'000'000'000)).reject_reason, "time_not_increasing");

  Scan all_nan = simple_scan(2'200'000'000);
  for (auto& r : all_nan.ranges_m) r = std::nanf("");
  EXPECT_EQ(slam.add_scan(all_nan).reject_reason, "too_few_points");

  Scan some_nan = simple_scan(2'300'000'000);
  for (std::size_t i = 0; i < some_nan.ranges_m.size(); i += 3) some_nan.ranges_m[i] = std::nanf("");
  some_nan.angles_rad[1] = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(slam.add_scan(some_nan).accepted);

  Scan no_return = simple_scan(2'400'000'000);
  for (auto& r : no_return.ranges_m) r = no_return.range_max_m;
  EXPECT_EQ(slam.add_scan(no_return).reject_reason, "too_few_points");

  Scan wrong_times = simple_scan(2'500'000'000);
  wrong_times.time_offsets_s.assign(wrong_times.ranges_m.size() - 1, 0.0f);  // one short
  EXPECT_EQ(slam.add_scan(wrong_times).reject_reason, "malformed");

  // Point times NaN or more than scan_time_offset_max_s (1 s) from the stamp: those points dropped.
  Scan bad_times = simple_scan(2'600'000'000);
  bad_times.time_offsets_s.assign(bad_times.ranges_m.size(), -0.1f);
  bad_times.time_offsets_s[0] = std::nanf("");
  bad_times.time_offsets_s[1] = -5.0f;
  bad_times.time_offsets_s[2] = 1e30f;
  EXPECT_TRUE(slam.add_scan(bad_times).accepted);

  const auto c = slam.counters();
  EXPECT_EQ(c.scans_in, 10u);
  EXPECT_EQ(c.scans_accepted, 3u);
  EXPECT_EQ(c.rejected.at("empty"), 1u);
  EXPECT_EQ(c.rejected.at("malformed"), 2u);
  EXPECT_EQ(c.points_dropped.at("bad_time"), 3u);
  EXPECT_EQ(c.rejected.at("time_not_increasing"), 2u);
  EXPECT_EQ(c.rejected.at("too_few_points"), 2u);
  EXPECT_EQ(c.points_dropped.at("non_finite"), 360u + 120u + 1u);
  EXPECT_EQ(slam.trajectory().size(), 3u);
}

TEST(Slam, IgnoresJumpingOdometry) {
  SlamConfig config;
  config.use_odometry = true;
  Slam slam(config);
  Scan a = simple_scan(1'000'000'000);
  a.odometry = Rigid2{0.0, 0.0, 0.0};
  ASSERT_TRUE(slam.add_scan(a).accepted);
  Scan b = simple_scan(1'100'000'000);
  b.odometry = Rigid2{500.0, 0.0, 0.0};  // 5 km/s
  const ScanResult rb = slam.add_scan(b);
  ASSERT_TRUE(rb.accepted);
  EXPECT_NEAR(rb.pose.x, 0.0, 0.02);  // the scan matched where it was, odometry ignored
  Scan c = simple_scan(1'200'000'000);
  c.odometry = Rigid2{std::nan(""), 0.0, 0.0};
  EXPECT_TRUE(slam.add_scan(c).accepted);
  EXPECT_EQ(slam.counters().odometry_ignored, 2u);
}

// A drive along the room's lower wall with odometry, 0.1 m a scan, in which one scan is logged
// late: stamped 10 ms after the scan at x = 2.0 m, but taken at x = 1.2 m, where its odometry
// says it was (Intel's bursts). The odometry's step back, 0.8 m in 10 ms, is only a jump by the
// stamps. Returns the error (m) of that scan's pose and the largest error of the scans after it.
std::pair<double, double> scan_logged_late(double odometry_jump_min_m) {
  SlamConfig config;
  config.use_odometry = true;
  config.odometry_jump_min_m = odometry_jump_min_m;
  Slam slam(config);
  const auto world = test::make_room();
  std::mt19937 rng(5);
  test::ScanOptions o;
  o.noise_m = 0.01;
  const Rigid2 origin{-6.0, -3.0, 0.0};
  const auto add = [&](double along, std::int64_t t) {
    const Rigid2 pose{origin.x + along, origin.y, 0.0};
    Scan s = test::make_scan(world, pose, t, o, rng);
    s.odometry = Rigid2{along, 0.0, 0.0};
    const ScanResult r = slam.add_scan(s);
    EXPECT_TRUE(r.accepted) << r.reject_reason;
    return std::abs(r.pose.x - along) + std::abs(r.pose.y);
  };
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i <= 20; ++i, t += 172'000'000) add(0.1 * i, t);
  const double late = add(1.2, t - 172'000'000 + 10'000'000);
  double after = 0.0;
  for (int i = 21; i <= 40; ++i, t += 172'000'000) after = std::max(after, add(0.1 * i, t));
  return {late, after};
}

TEST(Slam, FollowsTheOdometryOfAScanLoggedLate) {
  const auto [late, after] = scan_logged_late(SlamConfig{}.odometry_jump_min_m);
  EXPECT_LT(late, 0.05);
  EXPECT_LT(after, 0.05);
  const auto [late_by_stamps, after_by_stamps] = scan_logged_late(0.0);
  EXPECT_GT(late_by_stamps, 0.3);
  std::printf("a scan logged late, 0.8 m back: error %.3f m (next scans %.3f) with odometry_jump_min_m, %.3f (%.3f) "
              "by the stamps alone\n",
              late, after, late_by_stamps, after_by_stamps);
}

TEST(Slam, DistrustsOdometryThatDisagreesWithTheMotionSoFar) {
  // A plausible-speed jump (0.8 m in 0.2 s, as MIT CSAIL's odometry has) while the scans say the
  // sensor stands still: the scan is matched around the extrapolation, not the odometry.
  SlamConfig config;
  config.use_odometry = true;
  Slam slam(config);
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i < 5; ++i, t += 200'000'000) {
    Scan s = simple_scan(t);
    s.odometry = Rigid2{0.0, 0.0, 0.0};
    ASSERT_TRUE(slam.add_scan(s).accepted);
  }
  Scan jump = simple_scan(t);
  jump.odometry = Rigid2{0.8, 0.0, 0.0};
  const ScanResult r = slam.add_scan(jump);
  ASSERT_TRUE(r.accepted);
  EXPECT_NEAR(r.pose.x, 0.0, 0.02);
  EXPECT_NEAR(r.pose.y, 0.0, 0.02);
  EXPECT_EQ(slam.counters().odometry_distrusted, 1u);
  EXPECT_STREQ(r.prediction_source, "distrusted");
  EXPECT_NEAR(r.predicted_local_pose.x, 0.0, 0.05);  // the extrapolation of a sensor standing still, not 0.8
  EXPECT_EQ(slam.counters().odometry_ignored, 0u);  // not an impossible speed
}

TEST(Slam, TakesDisagreeingOdometryWhenItsMatchScoresHigher) {
  // The sensor turns 0.3 rad a scan on the spot, then turns back: the extrapolation keeps turning,
  // the odometry (right) disagrees by 0.6 rad, beyond odometry_max_disagreement_rad, and beyond the
  // search window around the extrapolation. Matched from both, the odometry's match scores higher
  // and is taken (odometry_disagreement_match_both); without it the scan is matched around the
  // extrapolation and ends up off.
  for (const bool both : {true, false}) {
    SlamConfig config;
    config.use_odometry = true;
    config.odometry_disagreement_match_both = both;
    Slam slam(config);
    static const auto world = test::make_room();
    std::mt19937 rng(1);
    std::int64_t t = 1'000'000'000;
    double yaw = 0.0;
    ScanResult last;
    for (int i = 0; i < 12; ++i, t += 100'000'000) {
      if (i > 0) yaw += i < 11 ? 0.3 : -0.3;  // the first scan sets the frame
      Scan s = test::make_scan(world, {0.0, 0.0, yaw}, t, {}, rng);
      s.odometry = Rigid2{0.0, 0.0, yaw};
      last = slam.add_scan(s);
      ASSERT_TRUE(last.accepted) << i;
    }
    const double error = std::abs(wrap_pi(last.pose.theta - yaw));
    if (both) {
      EXPECT_EQ(slam.counters().odometry_vindicated, 1u);
      EXPECT_EQ(slam.counters().odometry_distrusted, 0u);
      EXPECT_LT(error, 0.01);
      EXPECT_STREQ(last.prediction_source, "vindicated");
    } else {
      EXPECT_EQ(slam.counters().odometry_vindicated, 0u);
      EXPECT_EQ(slam.counters().odometry_distrusted, 1u);
      EXPECT_GT(error, 0.1);
      EXPECT_STREQ(last.prediction_source, "distrusted");
    }
  }
}

TEST(Slam, ProvesOdometryWhoseRotationAgreesWithTheScans) {
  // The scans stand still. Odometry that says so too is proven good once the median of its
  // per-scan rotation disagreement over odometry_trust_scans (101) is below 0.25 deg: from the
  // 51st scan on. Odometry turning 0.6 deg a scan (trusted: within odometry_max_disagreement, but
  // the matches say otherwise) is never proven.
  for (const double turn : {0.0, 0.0105}) {
    SlamConfig config;
    config.use_odometry = true;
    Slam slam(config);
    std::int64_t t = 1'000'000'000;
    ScanResult last;
    for (int i = 0; i < 80; ++i, t += 100'000'000) {
      Scan s = simple_scan(t);
      s.odometry = Rigid2{0.0, 0.0, turn * i};
      last = slam.add_scan(s);
      ASSERT_TRUE(last.accepted);
    }
    if (turn == 0.0) {
      EXPECT_GE(slam.counters().odometry_proven, 25u);
      EXPECT_LE(slam.counters().odometry_proven, 30u);
      EXPECT_STREQ(last.prediction_source, "odometry_proven");
    } else {
      EXPECT_EQ(slam.counters().odometry_proven, 0u);
      EXPECT_STREQ(last.prediction_source, "odometry");
    }
    EXPECT_EQ(slam.counters().odometry_distrusted, 0u);
  }
}

// A long corridor (its end beyond the 30 m the SLAM uses), 1 deg beams over 180 deg as the
// Freiburg hospital's: one scan, a pause, then 0.2 m a scan with perfect odometry. The first
// submap is that one scan; with its never-observed cells at 0.1 the scans are pulled back into it
// and the match stays behind the odometry, with them neutral while it is young it follows.
double corridor_start_error(int young_scans, double fill_m) {
  std::vector<test::Segment> world;
  world.push_back({{-2.0, -1.5}, {60.0, -1.5}});
  world.push_back({{-2.0, 1.5}, {60.0, 1.5}});
  world.push_back({{-2.0, -1.5}, {-2.0, 1.5}});
  for (double x = 4.0; x < 60.0; x += 7.3) world.push_back({{x, 1.5}, {x + 0.4, 1.2}});  // a few door frames
  test::off_cell_edges(world);
  test::ScanOptions o;
  o.beams = 180;
  o.fov_rad = std::numbers::pi;
  o.range_max_m = 80.0f;
  o.noise_m = 0.01;
  std::mt19937 rng(3);
  SlamConfig config;
  config.use_odometry = true;
  config.local_unknown_young_scans = young_scans;
  config.surface_fill_max_gap_m = fill_m;
  Slam slam(config);
  std::int64_t t = 1'000'000'000;
  ScanResult last;
  double x = 0.0;
  for (int i = 0; i < 25; ++i) {
    Scan s = test::make_scan(world, {x, 0.0, 0.0}, t, o, rng);
    s.odometry = Rigid2{x, 0.0, 0.0};
    last = slam.add_scan(s);
    EXPECT_TRUE(last.accepted) << i;
    t += i == 0 ? 160'000'000'000 : 600'000'000;
    x += 0.2;
  }
  return std::abs(last.pose.x - (x - 0.2));
}

TEST(Slam, FollowsTheOdometryOutOfAFirstSubmapOfOneScan) {
  const SlamConfig defaults;
  // Without the surface fill, the young rule alone decides it.
  const double young = corridor_start_error(defaults.local_unknown_young_scans, 0.0);
  const double never = corridor_start_error(0, 0.0);
  EXPECT_LT(young, 0.1) << "never-young: " << never;
  EXPECT_GT(never, 0.5) << "young: " << young;
  // The surface fill (walls ahead held as walls, not cleared between the beams' spots) removes most
  // of the same pull on its own (measured 0.073 m), and with both the start follows.
  const double fill_only = corridor_start_error(0, defaults.surface_fill_max_gap_m);
  const double both = corridor_start_error(defaults.local_unknown_young_scans, defaults.surface_fill_max_gap_m);
  std::printf("corridor start, error after 24 scans: young rule %.3f, neither %.3f, fill only %.3f, both %.3f m\n",
              young, never, fill_only, both);
  EXPECT_LT(fill_only, 0.15);
  EXPECT_LT(both, 0.1);
}

// A scan after a 3 s gap in the data, without odometry, for which the sensor (a 180 deg scanner,
// as in ACES) turned 70 deg on the spot during the gap: the search around the last pose reaches at
// most correlative_angular_window_max_rad (40 deg), and its rotation cost would weigh a 70 deg turn
// by 0.2; the full-circle search after a gap (gap_search_margin) finds the turn.
double turn_during_a_gap(double margin, std::uint64_t* gap_turns) {
  SlamConfig config;
  config.gap_search_margin = margin;
  Slam slam(config);
  static const auto world = test::make_room();
  std::mt19937 rng(1);
  test::ScanOptions o;
  o.beams = 181;
  o.fov_rad = std::numbers::pi;
  const Eigen::Vector2d at(-4.0, -1.0);
  std::int64_t t = 1'000'000'000;
  // Turning on the spot 3 deg a scan before the gap, as ACES does: the map has seen 240 deg around.
  for (int i = 0; i <= 20; ++i, t += 100'000'000) {
    const double yaw = (60.0 - 3.0 * i) * std::numbers::pi / 180.0;
    EXPECT_TRUE(slam.add_scan(test::make_scan(world, {at.x(), at.y(), yaw}, t, o, rng)).accepted);
  }
  const double turn = -70.0 * std::numbers::pi / 180.0;
  t += 3'000'000'000;
  ScanResult r = slam.add_scan(test::make_scan(world, {at.x(), at.y(), turn}, t, o, rng));
  EXPECT_TRUE(r.accepted);
  // A few more scans at the turned pose: the error stays.
  for (int i = 0; i < 5; ++i) {
    t += 100'000'000;
    r = slam.add_scan(test::make_scan(world, {at.x(), at.y(), turn}, t, o, rng));
    EXPECT_TRUE(r.accepted);
  }
  *gap_turns = slam.counters().gap_turns;
  // The SLAM's frame is the first scan's pose (turned 60 deg).
  return std::abs(wrap_pi(r.pose.theta - (turn - 60.0 * std::numbers::pi / 180.0))) + r.pose.translation().norm();
}

TEST(Slam, FindsATurnMadeDuringAGapInTheData) {
  std::uint64_t turns = 0;
  const double found = turn_during_a_gap(SlamConfig{}.gap_search_margin, &turns);
  EXPECT_LT(found, 0.05);  // measured 0.029
  EXPECT_EQ(turns, 1u);
  const double missed = turn_during_a_gap(-1.0, &turns);
  EXPECT_GT(missed, 0.3);  // measured 1.21: the scan matched 1.2 rad off
  EXPECT_EQ(turns, 0u);
  std::printf("turn of 70 deg in a 3 s gap: error with the full-circle search %.4f, without %.4f (rad + m)\n", found,
              missed);
}

// A drive along the room's lower wall, 0.1 m a scan, in which one scan (the 40th) is garbled: it
// is the room seen turned 86 deg, beyond the matcher's angular window, as a scan logged with the
// wrong stamp or taken mid-spin would be. Returns the map's cells that the run marks occupied but
// lie farther than 0.25 m from every wall of the room (phantom walls), and the counters.
std::pair<int, SlamCounters> phantom_cells_after_a_garbled_scan(double node_min_score_ratio) {
  SlamConfig config;
  config.node_min_score_ratio = node_min_score_ratio;
  Slam slam(config);
  const auto world = test::make_room();
  std::mt19937 rng(3);
  test::ScanOptions o;
  o.noise_m = 0.01;
  const Rigid2 origin{-6.0, -3.0, 0.0};
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i < 70; ++i, t += 172'000'000) {
    const Rigid2 pose{origin.x + 0.1 * i, origin.y, 0.0};
    const Rigid2 seen = i == 40 ? Rigid2{pose.x, pose.y, 1.5} : pose;
    EXPECT_TRUE(slam.add_scan(test::make_scan(world, seen, t, o, rng)).accepted);
  }
  slam.finish();
  const OccupancyMap map = slam.map();
  int phantom = 0;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      if (map.data[static_cast<std::size_t>(y) * map.width + x] < 55) continue;
      const Eigen::Vector2d in_map(map.origin_x_m + (x + 0.5) * map.resolution_m,
                                   map.origin_y_m + (y + 0.5) * map.resolution_m);
      if (test::wall_distance_m(world, origin * in_map) > 0.25) ++phantom;
    }
  }
  return {phantom, slam.counters()};
}

TEST(Slam, KeepsAPoorlyMatchedScanOutOfTheMap) {
  const auto [kept_out, with_rule] = phantom_cells_after_a_garbled_scan(SlamConfig{}.node_min_score_ratio);
  const auto [mapped, without_rule] = phantom_cells_after_a_garbled_scan(0.0);
  // The garbled scan, and (measured with the shipped defaults) the scan after it, whose prediction
  // runs through the garbled scan's pose.
  EXPECT_GE(with_rule.low_score_scans, 1u);
  EXPECT_LE(with_rule.low_score_scans, 2u);
  EXPECT_EQ(without_rule.low_score_scans, 0u);
  EXPECT_LE(kept_out, 2);  // measured 0
  EXPECT_GE(mapped, 10);   // measured 17: the garbled scan's walls, turned 86 deg
  std::printf("a garbled scan: %d phantom occupied cells with the low-score rule, %d without\n", kept_out, mapped);
}

// Proven odometry bounds the rotation search: after 80 scans standing still with odometry that says
// so, a scan turned 0.3 rad while the odometry says it did not is matched within the bound of the
// odometry's rotation; with the bound off it follows the scan.
double turn_against_proven_odometry(double window_rad) {
  SlamConfig config;
  config.use_odometry = true;
  config.odometry_proven_angular_window_rad = window_rad;
  Slam slam(config);
  static const auto world = test::make_room();
  std::mt19937 rng(1);
  std::int64_t t = 1'000'000'000;
  for (int i = 0; i < 80; ++i, t += 100'000'000) {
    Scan s = test::make_scan(world, {0.0, 0.0, 0.0}, t, {}, rng);
    s.odometry = Rigid2{0.0, 0.0, 0.0};
    EXPECT_TRUE(slam.add_scan(s).accepted);
  }
  Scan turned = test::make_scan(world, {0.0, 0.0, 0.3}, t, {}, rng);
  turned.odometry = Rigid2{0.0, 0.0, 0.0};
  const ScanResult r = slam.add_scan(turned);
  EXPECT_TRUE(r.accepted);
  EXPECT_STREQ(r.prediction_source, "odometry_proven");
  return r.pose.theta;
}

TEST(Slam, ProvenOdometryBoundsTheRotationSearch) {
  const double bound = SlamConfig{}.odometry_proven_angular_window_rad;
  ASSERT_GT(bound, 0.0);
  // The refinement may take the angle a little beyond the search's bound, not to the scan's 0.3.
  const double bounded = turn_against_proven_odometry(bound);
  EXPECT_LT(std::abs(bounded), bound + 0.04);
  EXPECT_NEAR(turn_against_proven_odometry(0.0), 0.3, 0.01);
  EXPECT_NEAR(turn_against_proven_odometry(0.5), 0.3, 0.01);  // a bound wider than the turn
}

// The room's survey with perfect odometry: the matches across walls (surface normals and the
// free-direction floor) act only on scans without odometry, so with odometry the trajectory is the
// one without them, to the bit; with `surface_normals_with_odometry` they act
// until the odometry is proven (never here: 60 scans, 51 needed), and without odometry always.
std::vector<TrajectoryPose> room_survey(bool odometry, bool normals, bool with_odometry) {
  const auto world = test::make_room();
  const auto path = survey_path(0.1);
  std::mt19937 rng(5);
  test::ScanOptions o;
  o.beams = 400;
  o.noise_m = 0.01;
  SlamConfig config;
  config.use_odometry = odometry;
  config.refine_surface_normals = normals;
  config.surface_normals_with_odometry = with_odometry;
  Slam slam(config);
  std::int64_t t = 1'000'000'000;
  for (std::size_t i = 0; i < std::min<std::size_t>(path.size(), 60); ++i, t += 172'000'000) {
    Scan s = test::make_scan(world, path[i], t, o, rng);
    if (odometry) s.odometry = path[i];
    EXPECT_TRUE(slam.add_scan(s).accepted);
  }
  return slam.trajectory();
}

bool same_trajectory(const std::vector<TrajectoryPose>& a, const std::vector<TrajectoryPose>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].pose.x != b[i].pose.x || a[i].pose.y != b[i].pose.y || a[i].pose.theta != b[i].pose.theta) return false;
  }
  return true;
}

TEST(Slam, MatchesAcrossWallsOnlyWithoutOdometry) {
  const auto plain_odometry = room_survey(true, false, false);
  EXPECT_TRUE(same_trajectory(room_survey(true, true, false), plain_odometry));
  EXPECT_FALSE(same_trajectory(room_survey(true, true, true), plain_odometry));
  EXPECT_FALSE(same_trajectory(room_survey(false, true, false), room_survey(false, false, false)));
  EXPECT_TRUE(SlamConfig{}.refine_surface_normals);
  EXPECT_FALSE(SlamConfig{}.surface_normals_with_odometry);
}

TEST(Slam, TrajectoryHasOnePosePerAcceptedScanWithItsStamp) {
  Slam slam;
  for (int i = 0; i < 5; ++i) slam.add_scan(simple_scan(1'000'000'000 + i * 100'000'000LL));
  const auto t = slam.trajectory();
  ASSERT_EQ(t.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(t[static_cast<std::size_t>(i)].stamp_ns, 1'000'000'000 + i * 100'000'000LL);
}

// Poses 0.1 m apart along a turning path (0.05 rad a step), in the frame of the first.
std::vector<Rigid2> turning_path(int n) {
  std::vector<Rigid2> poses{Rigid2::identity()};
  for (int i = 1; i < n; ++i) poses.push_back(poses.back() * Rigid2{0.1, 0.0, 0.05});
  return poses;
}

TEST(MedianMotion, IsTheMotionPerScanOfASteadyPath) {
  const Rigid2 m = median_motion(turning_path(8));
  EXPECT_NEAR(m.x, 0.1, 1e-12);
  EXPECT_NEAR(m.y, 0.0, 1e-12);
  EXPECT_NEAR(m.theta, 0.05, 1e-12);
  const Rigid2 none = median_motion({Rigid2{1.0, 2.0, 0.3}});
  EXPECT_EQ(none.x, 0.0);
  EXPECT_EQ(none.theta, 0.0);
}

TEST(MedianMotion, IgnoresAScanLoggedOutOfOrder) {
  // Intel's log: one scan from 0.7 m further on, then the path goes on from where it was. The mean
  // motion over the window (first to last pose) counts the jump; the median does not.
  std::vector<Rigid2> poses = turning_path(8);
  poses[3] = poses[3] * Rigid2{0.7, 0.0, 0.0};
  const Rigid2 m = median_motion(poses);
  EXPECT_NEAR(m.x, 0.1, 1e-9);
  EXPECT_NEAR(m.theta, 0.05, 1e-9);
  // Out of order at the start of the window: the mean per scan is off by 0.7 / 7 m.
  std::vector<Rigid2> early = turning_path(8);
  early[0] = early[0] * Rigid2{-0.7, 0.0, 0.0};
  const Rigid2 mean_delta = early.front().inverse() * early.back();
  EXPECT_GT(std::abs(mean_delta.norm() / 7.0 - 0.1), 0.05);
  const Rigid2 robust = median_motion(early);
  EXPECT_NEAR(robust.x, 0.1, 1e-9);
  EXPECT_NEAR(robust.y, 0.0, 1e-9);
}

TEST(MedianMotion, EvenCountsTakeTheMeanOfTheMiddleTwo) {
  const std::vector<Rigid2> poses{Rigid2::identity(), Rigid2{0.1, 0.0, 0.0}, Rigid2{0.3, 0.0, 0.0}};
  EXPECT_NEAR(median_motion(poses).x, 0.15, 1e-12);
}

TEST(Slam, MeanExtrapolationAlsoMapsTheRoom) {
  // The default extrapolates with the median motion (velocity_median_scans); the mean over
  // velocity_scans, the setting before, still works.
  ASSERT_GT(SlamConfig{}.velocity_median_scans, 0);
  RoomOptions options;
  options.velocity_median_scans = 0;
  const RoomRun run = run_room(options);
  const auto [rms, worst] = position_error(run);
  std::printf("simulated room, mean extrapolation: position error RMS %.4f m, max %.4f m\n", rms, worst);
  EXPECT_LT(rms, 0.05);
  EXPECT_LT(worst, 0.25);
  EXPECT_GT(run.counters.loop_closures, 0u);
}

TEST(SlamConfig, ShippedFileLoadsAndUnknownKeysAreRejected) {
  const std::string shipped = std::string(FLYDAR_SOURCE_DIR) + "/services/slam/config/slam.yaml";
  const SlamConfig c = load_slam_config_file(shipped);
  EXPECT_DOUBLE_EQ(c.resolution_m, SlamConfig{}.resolution_m);
  EXPECT_FALSE(c.use_odometry);
  ConfigMap bad = ConfigMap::from_string("resolution_m: 0.05\nresolutoin_m: 0.1\n", "bad.yaml");
  SlamConfig out;
  load_slam_config(bad, out);
  EXPECT_THROW(bad.finish(), ConfigError);
  ConfigMap wrong = ConfigMap::from_string("scans_per_submap: many\n", "wrong.yaml");
  EXPECT_THROW(load_slam_config(wrong, out), ConfigError);
  EXPECT_THROW(load_slam_config_file("/nonexistent/slam.yaml"), ConfigError);
}

}  // namespace
}  // namespace flydar::slam
