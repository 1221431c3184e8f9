#include "flydar/ground/view_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace flydar::ground {
namespace {
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT0 = 1'765'000'000'000'000'000;

RateSample rate(std::uint32_t seq, std::int64_t stamp) {
  RateSample r;
  r.seq = seq;
  r.stamp_ns = stamp;
  r.rate_hz = 7.0;
  r.rate_rad_s = 7.0 * 2 * M_PI;
  r.heading_rad = 1.0;
  r.heading_valid = true;
  r.state = EstimatorState::Tracking;
  return r;
}

ScanSample scan(std::uint32_t seq, std::size_t points, std::int64_t end) {
  ScanSample s;
  s.seq = s.revolution = seq;
  s.start_ns = end - 140 * kMs;
  s.end_ns = end;
  for (std::size_t i = 0; i < points; ++i) {
    s.angles_rad.push_back(static_cast<float>(i) * 0.01f);
    s.ranges_m.push_back(i % 4 == 0 ? 0.0f : 2.0f);  // every fourth point without a return
    s.quality.push_back(i % 4 == 0 ? 0 : 100);
  }
  return s;
}

HealthSample health(const std::string& service) {
  HealthSample h;
  h.service = service;
  h.samples_in = 10;
  return h;
}
}  // namespace

TEST(GroundView, LossFromSequenceGapsOnEachTopic) {
  GroundView v;
  // Rate: 1000 samples with every tenth missing (a lossy best-effort link).
  std::uint32_t sent = 0;
  for (std::uint32_t seq = 0; seq < 1000; ++seq) {
    if (seq % 10 == 5) continue;
    ++sent;
    EXPECT_TRUE(v.on_rate(rate(seq, kT0 + seq * kMs), kT0 + seq * kMs + 3 * kMs));
  }
  // Scans: all of them.
  for (std::uint32_t seq = 0; seq < 20; ++seq) v.on_scan(scan(seq, 100, kT0 + seq * 150 * kMs), kT0 + seq * 150 * kMs + 20 * kMs);
  const auto st = v.state(kT0 + 3000 * kMs);
  const auto& r = st.topic(Topic::Rate);
  EXPECT_EQ(r.received, sent);
  EXPECT_EQ(r.seq.lost, 100u);
  EXPECT_NEAR(r.seq.loss_ratio(), 0.1, 1e-9);
  EXPECT_NEAR(r.latency_p50_ms, 3.0, 1e-9);
  EXPECT_EQ(st.topic(Topic::Scan).seq.lost, 0u);
  EXPECT_NEAR(st.topic(Topic::Scan).latency_p50_ms, 20.0, 1e-9);  // scan end -> arrival
  ASSERT_TRUE(st.scan.has_value());
  EXPECT_EQ(st.scan->points, 100u);
  EXPECT_EQ(st.scan->returns, 75u);
  EXPECT_NEAR(st.scan->duration_s, 0.14, 1e-9);
  EXPECT_EQ(st.scan_points_mean, 100.0);
}

TEST(GroundView, StaleServicesAreFlagged) {
  ViewConfig cfg;
  cfg.stale_after_s = 3.0;
  GroundView v(cfg);
  v.on_health(health("imu-gateway"), kT0);
  v.on_health(health("rate-estimator"), kT0 + 4000 * kMs);
  auto st = v.state(kT0 + 5000 * kMs);
  ASSERT_EQ(st.services.size(), 2u);
  EXPECT_EQ(st.services[0].last.service, "imu-gateway");
  EXPECT_TRUE(st.services[0].stale);
  EXPECT_NEAR(st.services[0].age_s, 5.0, 1e-9);
  EXPECT_FALSE(st.services[1].stale);
  EXPECT_EQ(st.stale_services, 1u);
  // A new report makes it fresh again.
  v.on_health(health("imu-gateway"), kT0 + 5000 * kMs);
  EXPECT_EQ(v.state(kT0 + 5100 * kMs).stale_services, 0u);
}

TEST(GroundView, TrajectoryLoopClosuresAndPath) {
  GroundView v;
  for (std::uint32_t i = 0; i < 5; ++i) {
    PoseSample p;
    p.seq = i;
    p.stamp_ns = kT0 + i * 150 * kMs;
    p.x_m = i;  // 1 m steps along x
    p.loop_closed = i == 3;
    EXPECT_TRUE(v.on_pose(p, p.stamp_ns + kMs));
  }
  const auto st = v.state(kT0 + kMs * 1000);
  EXPECT_EQ(st.poses, 5u);
  EXPECT_EQ(st.loop_closures, 1u);
  EXPECT_NEAR(st.path_length_m, 4.0, 1e-12);
  ASSERT_TRUE(st.pose.has_value());
  EXPECT_EQ(st.pose->x_m, 4.0);
  EXPECT_EQ(v.trajectory().size(), 5u);
}

TEST(GroundView, TrajectoryIsBounded) {
  ViewConfig cfg;
  cfg.trajectory_max_poses = 100;
  GroundView v(cfg);
  for (std::uint32_t i = 0; i < 1000; ++i) {
    PoseSample p;
    p.seq = i;
    p.x_m = i;
    v.on_pose(p, kT0);
  }
  EXPECT_LE(v.trajectory().size(), 100u);
  EXPECT_EQ(v.trajectory().back().x_m, 999.0);
  EXPECT_EQ(v.trajectory().size() + v.trajectory_forgotten(), 1000u);
}

TEST(GroundView, MapSummary) {
  GroundView v;
  MapSample m;
  m.seq = 3;
  m.map = OccupancyMap::filled(10, 20, 0.5, OccupancyMap::kUnknown);
  for (int c = 0; c < 10; ++c) m.map.set(c, 0, OccupancyMap::kFree);
  m.map.set(0, 1, OccupancyMap::kOccupied);
  EXPECT_TRUE(v.on_map(m, kT0));
  const auto st = v.state(kT0);
  ASSERT_TRUE(st.map.has_value());
  EXPECT_EQ(st.map->width, 10);
  EXPECT_EQ(st.map->known_cells, 11u);
  EXPECT_EQ(st.map->occupied_cells, 1u);
  EXPECT_NEAR(st.map->known_area_m2, 11 * 0.25, 1e-12);
  ASSERT_TRUE(v.map().has_value());
  EXPECT_EQ(v.map()->map.cells, m.map.cells);
}

TEST(GroundView, BadSamplesAreRejectedAndCounted) {
  GroundView v;
  RateSample r = rate(1, kT0);
  r.rate_hz = std::nan("");
  EXPECT_FALSE(v.on_rate(r, kT0));
  ScanSample s = scan(1, 10, kT0);
  s.ranges_m.pop_back();
  EXPECT_FALSE(v.on_scan(s, kT0));
  ScanSample backwards = scan(2, 10, kT0);
  backwards.end_ns = backwards.start_ns - 1;
  EXPECT_FALSE(v.on_scan(backwards, kT0));
  MapSample m;
  m.map = OccupancyMap::filled(4, 4, 0.1);
  m.map.cells.pop_back();
  EXPECT_FALSE(v.on_map(m, kT0));
  m.map = OccupancyMap::filled(4, 4, 0.0);
  EXPECT_FALSE(v.on_map(m, kT0));
  PoseSample p;
  p.yaw_rad = INFINITY;
  EXPECT_FALSE(v.on_pose(p, kT0));
  EXPECT_FALSE(v.on_health(HealthSample{}, kT0));

  const auto st = v.state(kT0);
  EXPECT_EQ(st.rejected_total, 7u);
  EXPECT_EQ(st.rejected.at("flydar/scan: array sizes differ"), 1u);
  EXPECT_EQ(st.rejected.at("flydar/map: cell count != width x height"), 1u);
  EXPECT_FALSE(st.rate.has_value());
  EXPECT_FALSE(st.map.has_value());
  EXPECT_EQ(st.topic(Topic::Rate).received, 0u);  // rejected samples do not count as received
}

TEST(GroundView, TruthIsShownWhenPresent) {
  GroundView v;
  EXPECT_FALSE(v.state(kT0).truth_rate.has_value());
  v.on_truth_rate({kT0, 7.01, 0.5}, kT0);
  v.on_truth_pose({kT0, 1.0, 2.0, 0.5, 0.1}, kT0);
  const auto st = v.state(kT0);
  EXPECT_EQ(st.truth_rate->rate_hz, 7.01);
  EXPECT_EQ(st.truth_pose->y_m, 2.0);
  EXPECT_EQ(st.topic(Topic::TruthRate).received, 1u);
}

}  // namespace flydar::ground
