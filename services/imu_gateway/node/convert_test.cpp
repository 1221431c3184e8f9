#include "convert.hpp"

#include <gtest/gtest.h>

#include "flydar/dds/convert.hpp"

using namespace flydar;
using namespace flydar::imu;

TEST(ImuConvert, EveryFieldArrives) {
  ImuSample s;
  s.stamp_ns = 1'704'067'200'123'456'789LL;
  s.device_time_us = 30'000'123;
  s.seq = 7;
  s.link_seq = 200;
  s.source = Source::ScaledImu;
  s.gyro = {0.1, -0.2, 34.9};
  s.accel = {-30.1, -10.2, -9.8};
  s.mag = {0.21, -0.05, -0.12};
  s.fresh = kFreshGyro | kFreshMag;
  s.gyro_clipping = kClipZ;
  s.gyro_range_rad_s = 32.767;
  s.temperature_c = 35.5f;
  const auto m = to_msg(s);
  EXPECT_EQ(dds::from_msg_time(m.stamp()), s.stamp_ns);
  EXPECT_EQ(m.device_time_us(), 30'000'123u);
  EXPECT_EQ(m.seq(), 7u);
  EXPECT_EQ(m.link_seq(), 200);
  EXPECT_EQ(m.source(), msg::IMU_SOURCE_SCALED_IMU);
  EXPECT_EQ(m.gyro().z(), 34.9);
  EXPECT_EQ(m.accel().y(), -10.2);
  EXPECT_EQ(m.mag().z(), -0.12);
  EXPECT_EQ(m.fresh(), msg::IMU_FRESH_GYRO | msg::IMU_FRESH_MAG);
  EXPECT_EQ(m.gyro_clipping(), msg::IMU_CLIP_Z);
  EXPECT_EQ(m.gyro_range_rad_s(), 32.767);
  EXPECT_EQ(m.temperature_c(), 35.5f);
}
