#include "convert.hpp"

#include <gtest/gtest.h>

#include "flydar/dds/convert.hpp"

namespace flydar::ground {

TEST(GroundConvert, RateEstimate) {
  msg::RateEstimate m;
  m.stamp(dds::to_msg_time(1'765'000'000'123'456'789));
  m.seq(42);
  m.method(msg::ESTIMATOR_METHOD_PAPER);
  m.state(msg::ESTIMATOR_LOST);
  m.rate_rad_s(44.0);
  m.rate_hz(7.0);
  m.heading_rad(1.5);
  m.heading_valid(true);
  m.gyro_bias_rad_s(9.0);
  m.rate_variance(0.01);
  m.gyro_saturated(true);
  m.revolution(77);
  const RateSample s = from_msg(m);
  EXPECT_EQ(s.stamp_ns, 1'765'000'000'123'456'789);
  EXPECT_EQ(s.seq, 42u);
  EXPECT_EQ(s.method, EstimatorMethod::Paper);
  EXPECT_EQ(s.state, EstimatorState::Lost);
  EXPECT_EQ(s.rate_rad_s, 44.0);
  EXPECT_EQ(s.rate_hz, 7.0);
  EXPECT_EQ(s.heading_rad, 1.5);
  EXPECT_TRUE(s.heading_valid);
  EXPECT_EQ(s.gyro_bias_rad_s, 9.0);
  EXPECT_EQ(s.rate_variance, 0.01);
  EXPECT_TRUE(s.gyro_saturated);
  EXPECT_EQ(s.revolution, 77u);
}

TEST(GroundConvert, PlanarScan) {
  msg::PlanarScan m;
  m.start_stamp(dds::to_msg_time(1'000'000'000));
  m.end_stamp(dds::to_msg_time(1'150'000'000));
  m.revolution(3);
  m.seq(4);
  m.angles_rad({1.0f, 0.5f});
  m.ranges_m({2.0f, 0.0f});
  m.quality({10, 0});
  m.mean_rate_rad_s(40.0);
  m.range_min_m(0.2f);
  m.range_max_m(12.0f);
  const ScanSample s = from_msg(m);
  EXPECT_EQ(s.start_ns, 1'000'000'000);
  EXPECT_EQ(s.end_ns, 1'150'000'000);
  EXPECT_EQ(s.revolution, 3u);
  EXPECT_EQ(s.seq, 4u);
  EXPECT_EQ(s.angles_rad, (std::vector<float>{1.0f, 0.5f}));
  EXPECT_EQ(s.ranges_m, (std::vector<float>{2.0f, 0.0f}));
  EXPECT_EQ(s.quality, (std::vector<std::uint8_t>{10, 0}));
  EXPECT_EQ(s.mean_rate_rad_s, 40.0);
  EXPECT_EQ(s.range_min_m, 0.2f);
  EXPECT_EQ(s.range_max_m, 12.0f);
}

TEST(GroundConvert, PoseAndMap) {
  msg::Pose2DStamped p;
  p.stamp(dds::to_msg_time(5));
  p.seq(8);
  p.scan_revolution(9);
  p.pose().x(1.0);
  p.pose().y(-2.0);
  p.pose().yaw(0.5);
  p.covariance()[4] = 0.25;
  p.loop_closed(true);
  const PoseSample ps = from_msg(p);
  EXPECT_EQ(ps.stamp_ns, 5);
  EXPECT_EQ(ps.seq, 8u);
  EXPECT_EQ(ps.scan_revolution, 9u);
  EXPECT_EQ(ps.x_m, 1.0);
  EXPECT_EQ(ps.y_m, -2.0);
  EXPECT_EQ(ps.yaw_rad, 0.5);
  EXPECT_EQ(ps.covariance[4], 0.25);
  EXPECT_TRUE(ps.loop_closed);

  msg::OccupancyGrid g;
  g.stamp(dds::to_msg_time(6));
  g.seq(2);
  g.resolution_m(0.05f);
  g.width(2);
  g.height(1);
  g.origin().x(-3.0);
  g.origin().y(-4.0);
  g.origin().yaw(0.1);
  g.data({-1, 100});
  const MapSample ms = from_msg(g);
  EXPECT_EQ(ms.seq, 2u);
  EXPECT_EQ(ms.map.width, 2);
  EXPECT_EQ(ms.map.height, 1);
  EXPECT_FLOAT_EQ(static_cast<float>(ms.map.resolution_m), 0.05f);
  EXPECT_EQ(ms.map.origin.x_m, -3.0);
  EXPECT_EQ(ms.map.origin.yaw_rad, 0.1);
  EXPECT_EQ(ms.map.cells, (std::vector<std::int8_t>{-1, 100}));
  EXPECT_TRUE(ms.map.valid());
  g.width(0x80000000u);  // wider than the core can hold: comes out invalid
  EXPECT_FALSE(from_msg(g).map.valid());
}

TEST(GroundConvert, HealthAndTruth) {
  msg::Health h;
  h.service("slam");
  h.stamp(dds::to_msg_time(7));
  h.host("ground");
  h.pid(1234);
  h.level(msg::HEALTH_WARN);
  h.message("behind");
  h.uptime_s(12.5);
  h.samples_in(10);
  h.samples_out(9);
  h.rejected(1);
  h.dropped(2);
  msg::Counter c;
  c.name("nan");
  c.value(1);
  h.rejected_by_reason({c});
  h.latency_p50_ms(1.5);
  h.latency_p99_ms(3.5);
  h.latency_max_ms(4.5);
  h.cpu_percent(25.0);
  h.rss_mb(100.0);
  const HealthSample s = from_msg(h);
  EXPECT_EQ(s.service, "slam");
  EXPECT_EQ(s.host, "ground");
  EXPECT_EQ(s.pid, 1234u);
  EXPECT_EQ(s.level, HealthLevel::Warn);
  EXPECT_EQ(s.message, "behind");
  EXPECT_EQ(s.uptime_s, 12.5);
  EXPECT_EQ(s.samples_in, 10u);
  EXPECT_EQ(s.samples_out, 9u);
  EXPECT_EQ(s.rejected, 1u);
  EXPECT_EQ(s.dropped, 2u);
  ASSERT_EQ(s.rejected_by_reason.size(), 1u);
  EXPECT_EQ(s.rejected_by_reason[0], (std::pair<std::string, std::uint64_t>{"nan", 1}));
  EXPECT_EQ(s.latency_p99_ms, 3.5);
  EXPECT_EQ(s.cpu_percent, 25.0);
  EXPECT_EQ(s.rss_mb, 100.0);

  msg::TruthRate tr;
  tr.stamp(dds::to_msg_time(8));
  tr.rate_hz(7.5);
  tr.heading_rad(2.0);
  const auto trs = from_msg(tr);
  EXPECT_EQ(trs.stamp_ns, 8);
  EXPECT_EQ(trs.rate_hz, 7.5);
  EXPECT_EQ(trs.heading_rad, 2.0);
  msg::TruthPose tp;
  tp.position_m().x(1.0);
  tp.position_m().y(2.0);
  tp.position_m().z(3.0);
  tp.yaw_rad(0.7);
  const auto tps = from_msg(tp);
  EXPECT_EQ(tps.x_m, 1.0);
  EXPECT_EQ(tps.z_m, 3.0);
  EXPECT_EQ(tps.yaw_rad, 0.7);
}

}  // namespace flydar::ground
