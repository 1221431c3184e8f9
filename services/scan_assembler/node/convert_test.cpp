#include "convert.hpp"

#include <gtest/gtest.h>

#include "flydar/dds/convert.hpp"

using namespace flydar::scan;
namespace msg = flydar::msg;

TEST(ScanAssemblerConvert, RateEstimateToSample) {
  msg::RateEstimate m;
  m.stamp(flydar::dds::to_msg_time(1'700'000'000'123'456'789LL));
  m.seq(77);
  m.state(msg::ESTIMATOR_TRACKING);
  m.rate_rad_s(36.5);
  m.heading_rad(1.25);
  m.heading_valid(true);
  const RateSample r = from_msg(m);
  EXPECT_EQ(r.t_ns, 1'700'000'000'123'456'789LL);
  EXPECT_EQ(r.seq, 77u);
  EXPECT_EQ(r.state, RateState::Tracking);
  EXPECT_DOUBLE_EQ(r.rate_rad_s, 36.5);
  EXPECT_DOUBLE_EQ(r.heading_rad, 1.25);
  EXPECT_TRUE(r.heading_valid);
  m.state(msg::ESTIMATOR_LOST);
  EXPECT_EQ(from_msg(m).state, RateState::Lost);
  m.state(msg::ESTIMATOR_INITIALISING);
  m.heading_valid(false);
  EXPECT_EQ(from_msg(m).state, RateState::Initialising);
  EXPECT_FALSE(from_msg(m).heading_valid);
}

TEST(ScanAssemblerConvert, RangeBatchToBlockSharesTheStorage) {
  msg::RangeBatch m;
  m.first_stamp(flydar::dds::to_msg_time(5'000'000'001LL));
  m.first_index(900);
  m.sample_period_s(62.5e-6);
  m.ranges_m({1.0f, 2.0f});
  m.quality({10, 0});
  const LaserBlock b = from_msg(m);
  EXPECT_EQ(b.first_ns, 5'000'000'001LL);
  EXPECT_EQ(b.first_index, 900u);
  EXPECT_DOUBLE_EQ(b.sample_period_s, 62.5e-6);
  ASSERT_EQ(b.ranges_m.size(), 2u);
  EXPECT_EQ(b.ranges_m.data(), m.ranges_m().data());
  EXPECT_EQ(b.quality[1], 0);
  EXPECT_TRUE(b.time_offsets_s.empty());
}

TEST(ScanAssemblerConvert, ScanToPlanarScan) {
  Scan s;
  s.start_ns = 10'000'000'000LL;
  s.end_ns = 10'160'000'000LL;
  s.revolution = 12;
  s.angle_mode = AngleMode::Paper;
  s.angles_rad = {1.5f, 1.4f};
  s.ranges_m = {2.0f, 0.0f};
  s.time_offsets_s = {0.0f, 0.0001f};
  s.quality = {100, 0};
  s.mean_rate_rad_s = 37.7;
  s.angular_resolution_rad = 0.002;
  s.range_min_m = 0.15f;
  s.range_max_m = 25.0f;
  const auto m = to_msg(s, 5);
  EXPECT_EQ(flydar::dds::from_msg_time(m.start_stamp()), s.start_ns);
  EXPECT_EQ(flydar::dds::from_msg_time(m.end_stamp()), s.end_ns);
  EXPECT_EQ(m.revolution(), 12u);
  EXPECT_EQ(m.seq(), 5u);
  EXPECT_EQ(m.angle_mode(), msg::SCAN_ANGLE_PAPER);
  EXPECT_EQ(m.angles_rad(), s.angles_rad);
  EXPECT_EQ(m.ranges_m(), s.ranges_m);
  EXPECT_EQ(m.time_offsets_s(), s.time_offsets_s);
  EXPECT_EQ(m.quality(), s.quality);
  EXPECT_DOUBLE_EQ(m.mean_rate_rad_s(), 37.7);
  EXPECT_DOUBLE_EQ(m.angular_resolution_rad(), 0.002);
  EXPECT_FLOAT_EQ(m.range_min_m(), 0.15f);
  EXPECT_FLOAT_EQ(m.range_max_m(), 25.0f);
}
