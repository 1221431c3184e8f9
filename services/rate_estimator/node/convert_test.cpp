#include "convert.hpp"

#include <gtest/gtest.h>

#include "flydar/dds/convert.hpp"

using namespace flydar;
using namespace flydar::rate;

TEST(RateConvert, ImuSampleToInputKeepsTimeFlagsAndAxes) {
  msg::ImuSample m;
  m.stamp(dds::to_msg_time(1'700'000'000'123'456'789LL));
  m.gyro(msg::Vector3());
  m.gyro().z(35.5);
  m.accel().x(-30.0);
  m.accel().y(-10.0);
  m.mag().x(0.2);
  m.mag().y(-0.1);
  m.mag().z(0.4);
  m.fresh(msg::IMU_FRESH_GYRO | msg::IMU_FRESH_MAG);
  m.gyro_clipping(msg::IMU_CLIP_Z);
  m.gyro_range_rad_s(34.9);
  const ImuInput in = from_msg(m);
  EXPECT_EQ(in.t_ns, 1'700'000'000'123'456'789LL);
  EXPECT_EQ(in.gyro_z_rad_s, 35.5);
  EXPECT_EQ(in.accel_x, -30.0);
  EXPECT_EQ(in.mag_y, -0.1);
  EXPECT_TRUE(in.mag_fresh);
  EXPECT_TRUE(in.gyro_fresh);
  EXPECT_FALSE(in.accel_fresh);
  EXPECT_TRUE(in.gyro_clipped);
  EXPECT_EQ(in.gyro_range_rad_s, 34.9);
  m.gyro_clipping(msg::IMU_CLIP_X);  // another axis clipping says nothing about z
  EXPECT_FALSE(from_msg(m).gyro_clipped);
}

TEST(RateConvert, OutputToMessageCarriesEveryField) {
  RateOutput o;
  o.t_ns = 1'700'000'000'000'000'001LL;
  o.method = Method::Paper;
  o.state = State::Lost;
  o.rate_rad_s = 2 * 3.141592653589793 * 6.0;
  o.heading_rad = 1.25;
  o.heading_valid = true;
  o.gyro_bias_rad_s = 2.5;
  o.rate_variance = 1e-4;
  o.heading_variance = 2e-4;
  o.gyro_saturated = true;
  o.revolution = 77;
  const auto m = to_msg(o, 42);
  EXPECT_EQ(dds::from_msg_time(m.stamp()), o.t_ns);
  EXPECT_EQ(m.seq(), 42u);
  EXPECT_EQ(m.method(), msg::ESTIMATOR_METHOD_PAPER);
  EXPECT_EQ(m.state(), msg::ESTIMATOR_LOST);
  EXPECT_NEAR(m.rate_hz(), 6.0, 1e-12);
  EXPECT_EQ(m.heading_rad(), 1.25);
  EXPECT_TRUE(m.heading_valid());
  EXPECT_EQ(m.gyro_bias_rad_s(), 2.5);
  EXPECT_EQ(m.rate_variance(), 1e-4);
  EXPECT_EQ(m.heading_variance(), 2e-4);
  EXPECT_TRUE(m.gyro_saturated());
  EXPECT_EQ(m.revolution(), 77u);
}
