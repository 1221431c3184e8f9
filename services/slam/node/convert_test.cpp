#include "convert.hpp"

#include <gtest/gtest.h>

#include "flydar/dds/convert.hpp"

namespace flydar::slam {
namespace {

TEST(SlamConvert, ScanFromMessageMarksNoReturns) {
  msg::PlanarScan m;
  m.end_stamp(dds::to_msg_time(1'234'000'000'123LL));
  m.angles_rad({0.0f, 0.5f, 1.0f});
  m.ranges_m({2.0f, 0.0f, 3.0f});
  m.quality({10, 0, 0});
  m.range_min_m(0.1f);
  m.range_max_m(12.0f);
  const Scan s = from_msg(m);
  EXPECT_EQ(s.stamp_ns, 1'234'000'000'123LL);
  ASSERT_EQ(s.ranges_m.size(), 3u);
  EXPECT_FLOAT_EQ(s.ranges_m[0], 2.0f);
  EXPECT_FLOAT_EQ(s.ranges_m[1], 12.0f);  // range 0: no return
  EXPECT_FLOAT_EQ(s.ranges_m[2], 12.0f);  // quality 0: no return
  EXPECT_FLOAT_EQ(s.range_min_m, 0.1f);
  EXPECT_FALSE(s.odometry);
  EXPECT_TRUE(s.time_offsets_s.empty());  // none in the message: an instantaneous scan
}

TEST(SlamConvert, PointTimesBecomeRelativeToTheEndStamp) {
  msg::PlanarScan m;
  m.start_stamp(dds::to_msg_time(10'000'000'000LL));
  m.end_stamp(dds::to_msg_time(10'170'000'000LL));
  m.angles_rad({0.0f, 0.5f, 1.0f});
  m.ranges_m({2.0f, 2.0f, 3.0f});
  m.quality({10, 10, 10});
  m.time_offsets_s({0.0f, 0.1f, 0.17f});
  const Scan s = from_msg(m);
  ASSERT_EQ(s.time_offsets_s.size(), 3u);
  EXPECT_NEAR(s.time_offsets_s[0], -0.17f, 1e-6f);
  EXPECT_NEAR(s.time_offsets_s[1], -0.07f, 1e-6f);
  EXPECT_NEAR(s.time_offsets_s[2], 0.0f, 1e-6f);
}

TEST(SlamConvert, PoseAndMapMessages) {
  ScanResult r;
  r.pose = {1.0, -2.0, 0.5};
  r.loop_closed = true;
  const auto p = to_pose_msg(r, 5'000'000'001LL, 7, 42);
  EXPECT_EQ(dds::from_msg_time(p.stamp()), 5'000'000'001LL);
  EXPECT_EQ(p.seq(), 7u);
  EXPECT_EQ(p.scan_revolution(), 42u);
  EXPECT_DOUBLE_EQ(p.pose().yaw(), 0.5);
  EXPECT_TRUE(p.loop_closed());
  EXPECT_GT(p.covariance()[0], 0.0);

  OccupancyMap map;
  map.resolution_m = 0.05;
  map.origin_x_m = -1.0;
  map.origin_y_m = 2.0;
  map.width = 2;
  map.height = 3;
  map.data = {-1, 0, 100, 50, 10, -1};
  const auto g = to_map_msg(map, 9, 1);
  EXPECT_EQ(g.width(), 2u);
  EXPECT_EQ(g.height(), 3u);
  EXPECT_FLOAT_EQ(g.resolution_m(), 0.05f);
  EXPECT_DOUBLE_EQ(g.origin().y(), 2.0);
  EXPECT_EQ(g.data(), map.data);
}

}  // namespace
}  // namespace flydar::slam
