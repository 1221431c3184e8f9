#include "convert.hpp"

#include <gtest/gtest.h>

#include "flydar/dds/convert.hpp"

using namespace flydar::laser;

TEST(LaserGatewayConvert, EveryFieldIsCopied) {
  LaserBatch b;
  b.first_ns = 1'700'000'001'250'000'000LL;
  b.first_index = 123456;
  b.seq = 42;
  b.sample_period_s = 62.5e-6;
  b.ranges_m = {1.0f, 0.0f, 2.5f};
  b.quality = {188, 0, 188};
  const auto m = to_msg(b, 0.15f, 25.0f);
  EXPECT_EQ(m.first_stamp().sec(), 1'700'000'001);
  EXPECT_EQ(m.first_stamp().nanosec(), 250'000'000u);
  EXPECT_EQ(flydar::dds::from_msg_time(m.first_stamp()), b.first_ns);
  EXPECT_EQ(m.first_index(), 123456u);
  EXPECT_EQ(m.seq(), 42u);
  EXPECT_DOUBLE_EQ(m.sample_period_s(), 62.5e-6);
  EXPECT_EQ(m.ranges_m(), b.ranges_m);
  EXPECT_EQ(m.quality(), b.quality);
  EXPECT_TRUE(m.time_offsets_s().empty());
  EXPECT_FLOAT_EQ(m.range_min_m(), 0.15f);
  EXPECT_FLOAT_EQ(m.range_max_m(), 25.0f);
}
