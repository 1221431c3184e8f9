// Simulator events -> contract messages.
#include "convert.hpp"

#include <gtest/gtest.h>

#include "flydar/dds/convert.hpp"

namespace flydar::sim::app {
namespace {

TEST(Convert, ImuSampleCarriesEveryField) {
  ImuMeasurement m;
  m.t_ns = 1'704'067'200'123'456'789LL;
  m.time_usec = 42'000'123;
  m.seq = 7;
  m.gyro_rad_s = {1, 2, 34.87};
  m.accel_m_s2 = {-40, -13, -9.8};
  m.mag_gauss = {0.3, -0.2, -0.12};
  m.fields_updated = 0x1FFF;
  m.gyro_clipping = 4;
  m.gyro_range_rad_s = 34.87;
  m.temperature_c = 35.5f;
  const msg::ImuSample s = to_imu_sample(m);
  EXPECT_EQ(dds::from_msg_time(s.stamp()), m.t_ns);
  EXPECT_EQ(s.device_time_us(), m.time_usec);
  EXPECT_EQ(s.seq(), 7u);
  EXPECT_EQ(s.source(), msg::IMU_SOURCE_SIMULATOR);
  EXPECT_EQ(s.gyro().z(), 34.87);
  EXPECT_EQ(s.accel().x(), -40);
  EXPECT_EQ(s.mag().y(), -0.2);
  EXPECT_EQ(s.fresh(), 0x01FF);  // only the contract's bits 0-8
  EXPECT_EQ(s.gyro_clipping(), 4);
  EXPECT_EQ(s.gyro_range_rad_s(), 34.87);
  EXPECT_EQ(s.temperature_c(), 35.5f);
}

TEST(Convert, TruthRateAndPose) {
  TruthState t;
  t.t_ns = 5'000'000'001;
  t.rate_rad_s = 36.4;
  t.rate_hz = 5.8;
  t.heading_rad = 1.25;
  t.rate_command_hz = 5.9;
  t.position_m = {1, 2, 3};
  t.roll_rad = 0.01;
  t.pitch_rad = -0.02;
  t.yaw_rad = 0.3;
  const auto r = to_truth_rate(t);
  EXPECT_EQ(r.stamp().sec(), 5);
  EXPECT_EQ(r.stamp().nanosec(), 1u);
  EXPECT_EQ(r.rate_hz(), 5.8);
  EXPECT_EQ(r.heading_rad(), 1.25);
  EXPECT_EQ(r.rate_command_hz(), 5.9);
  const auto p = to_truth_pose(t);
  EXPECT_EQ(p.position_m().z(), 3);
  EXPECT_EQ(p.pitch_rad(), -0.02);
  EXPECT_EQ(p.yaw_rad(), 0.3);
}

LaserSample sample(std::uint64_t i, float range, std::uint8_t q) {
  LaserSample s;
  s.index = i;
  s.t_ns = 1'000'000'000 + static_cast<std::int64_t>(i) * 62'500;
  s.range_m = range;
  s.quality = q;
  s.true_range_m = range + 0.01f;
  s.beam_angle_rad = 0.001 * static_cast<double>(i);
  return s;
}

TEST(Convert, LaserBatchesOfFixedSizeAndAtGaps) {
  LaserBatcher b(4, 62.5e-6, 0.2f, 25.0f);
  int done = 0;
  for (std::uint64_t i = 0; i < 9; ++i) done += b.add(sample(i, 2.0f + static_cast<float>(i), i == 2 ? 0 : 100));
  EXPECT_EQ(done, 2);
  EXPECT_EQ(b.batch().first_index(), 4u);
  EXPECT_EQ(b.batch().seq(), 1u);
  EXPECT_EQ(b.batch().ranges_m().size(), 4u);
  EXPECT_EQ(b.batch().ranges_m()[0], 6.0f);
  EXPECT_EQ(dds::from_msg_time(b.batch().first_stamp()), 1'000'000'000 + 4 * 62'500);
  EXPECT_EQ(b.truth().first_index(), 4u);
  EXPECT_EQ(b.truth().true_range_m()[1], 7.01f);
  EXPECT_FLOAT_EQ(b.truth().beam_angle_rad()[3], 0.007f);
  // A gap (the stream restarted at 100) closes the partial batch [8].
  EXPECT_TRUE(b.add(sample(100, 1.0f, 50)));
  EXPECT_EQ(b.batch().first_index(), 8u);
  EXPECT_EQ(b.batch().ranges_m().size(), 1u);
  EXPECT_TRUE(b.flush());
  EXPECT_EQ(b.batch().first_index(), 100u);
  EXPECT_FALSE(b.flush());

  LaserBatcher z(3, 62.5e-6, 0.2f, 25.0f);
  z.add(sample(0, 3.0f, 0));  // no return: range 0
  z.add(sample(1, 3.0f, 9));
  ASSERT_TRUE(z.add(sample(2, 3.0f, 9)));
  EXPECT_EQ(z.batch().ranges_m()[0], 0.0f);
  EXPECT_EQ(z.batch().quality()[0], 0);
  EXPECT_EQ(z.batch().quality()[1], 9);
  EXPECT_EQ(z.batch().range_max_m(), 25.0f);
}

}  // namespace
}  // namespace flydar::sim::app
