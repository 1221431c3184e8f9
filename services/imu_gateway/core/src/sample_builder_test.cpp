#include "flydar/imu_gateway/sample_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "flydar/imu_gateway/parser.hpp"

using namespace flydar;
using namespace flydar::imu;
using namespace flydar::mavlink;

namespace {

// Encodes then parses, so the builder sees exactly what the wire carries.
template <typename M>
Frame to_frame(const M& m, std::uint8_t seq = 0, std::uint8_t sysid = 1) {
  Parser p;
  Frame out;
  int n = 0;
  p.feed(encode_message(m, seq, sysid, 1), [&](const Frame& f) {
    out = f;
    ++n;
  });
  EXPECT_EQ(n, 1);
  return out;
}

HighresImu highres(std::uint64_t t_us, float gz = 10.0f, std::uint16_t fields = 0x3F) {
  HighresImu m;
  m.time_usec = t_us;
  m.zacc = -9.8f;
  m.zgyro = gz;
  m.xmag = 0.2f;
  m.ymag = 0.1f;
  m.zmag = 0.4f;
  m.fields_updated = fields;
  m.temperature = 40.0f;
  return m;
}

constexpr std::int64_t kMs = 1'000'000;

}  // namespace

TEST(SampleBuilder, HighresImuFreshBitsAndUnitsPassThrough) {
  SampleBuilder b;
  auto r1 = b.add(to_frame(highres(1000, 10.0f, 0x1FF)), 5 * kMs);
  auto r2 = b.add(to_frame(highres(5000, 10.0f, 0x03F)), 9 * kMs);
  ASSERT_TRUE(r1.sample && r2.sample);
  EXPECT_EQ(r1.sample->fresh, kFreshAccel | kFreshGyro | kFreshMag);
  EXPECT_EQ(r2.sample->fresh, kFreshAccel | kFreshGyro);  // magnetometer not updated
  EXPECT_DOUBLE_EQ(r2.sample->gyro.z, 10.0);
  EXPECT_NEAR(r2.sample->mag.x, 0.2, 1e-7);
  EXPECT_EQ(r2.sample->device_time_us, 5000u);
  EXPECT_EQ(r1.sample->seq, 0u);
  EXPECT_EQ(r2.sample->seq, 1u);
  EXPECT_EQ(r2.sample->source, Source::HighresImu);
  EXPECT_FLOAT_EQ(r2.sample->temperature_c, 40.0f);
}

TEST(SampleBuilder, ScaledImuFreshnessIsInferredFromChange) {
  SampleBuilder b;
  ScaledImu m;
  m.time_boot_ms = 10;
  m.zgyro = 5000;
  m.xmag = 200;
  auto r1 = b.add(to_frame(m), 20 * kMs);
  m.time_boot_ms = 14;
  m.zgyro = 5001;  // gyro changed, magnetometer did not
  auto r2 = b.add(to_frame(m), 24 * kMs);
  m.time_boot_ms = 18;
  m.xmag = 201;
  auto r3 = b.add(to_frame(m), 28 * kMs);
  ASSERT_TRUE(r1.sample && r2.sample && r3.sample);
  EXPECT_EQ(r1.sample->fresh, kFreshAccel | kFreshGyro | kFreshMag);
  EXPECT_EQ(r2.sample->fresh, kFreshGyro);
  EXPECT_EQ(r3.sample->fresh, kFreshMag);
  EXPECT_NEAR(r3.sample->gyro.z, 5.001, 1e-12);
  EXPECT_NEAR(r3.sample->mag.x, 0.201, 1e-12);
  EXPECT_EQ(r3.sample->device_time_us, 18000u);
  EXPECT_TRUE(std::isnan(r3.sample->temperature_c));  // 0 = not provided
}

TEST(SampleBuilder, FlagsClippingPerAxisWithTheMargin) {
  SampleBuilderConfig c;
  c.gyro_range_rad_s = 34.9;
  c.clip_margin = 0.01;
  SampleBuilder b(c);
  HighresImu m = highres(1000, 34.6f);  // >= 34.551: clipping
  m.xgyro = -34.9f;
  m.ygyro = 34.0f;                      // below the margin
  auto r = b.add(to_frame(m), kMs);
  ASSERT_TRUE(r.sample);
  EXPECT_EQ(r.sample->gyro_clipping, kClipX | kClipZ);
  EXPECT_DOUBLE_EQ(r.sample->gyro_range_rad_s, 34.9);
}

TEST(SampleBuilder, ScaledImuCannotCarryMoreThan32RadPerSecond) {
  SampleBuilder b;  // sensor range 34.9 rad/s, but int16 mrad/s stops at 32.767
  ScaledImu m;
  m.time_boot_ms = 1;
  m.zgyro = 32767;
  auto r = b.add(to_frame(m), kMs);
  ASSERT_TRUE(r.sample);
  EXPECT_NEAR(r.sample->gyro_range_rad_s, 32.767, 1e-9);
  EXPECT_EQ(r.sample->gyro_clipping, kClipZ);
}

TEST(SampleBuilder, RejectsNonFiniteGyroAndKeepsSamplesWithABadMagnetometer) {
  SampleBuilder b;
  ASSERT_TRUE(b.add(to_frame(highres(1000, 1.0f, 0x1FF)), kMs).sample);
  auto bad = highres(2000, std::numeric_limits<float>::quiet_NaN());
  auto r = b.add(to_frame(bad), 2 * kMs);
  EXPECT_FALSE(r.sample);
  ASSERT_NE(r.rejected, nullptr);
  EXPECT_STREQ(r.rejected, "non_finite");
  auto badmag = highres(3000, 1.0f, 0x1FF);
  badmag.ymag = std::numeric_limits<float>::infinity();
  auto r2 = b.add(to_frame(badmag), 3 * kMs);
  ASSERT_TRUE(r2.sample);
  EXPECT_EQ(r2.sample->fresh & kFreshMag, 0);
  EXPECT_NEAR(r2.sample->mag.y, 0.1, 1e-7);  // the last good reading
  EXPECT_EQ(b.rejections().at("non_finite"), 1u);
  EXPECT_EQ(b.rejections().at("mag_non_finite"), 1u);
}

TEST(SampleBuilder, RejectsDeviceTimesBeyondSixtyFourBitNanoseconds) {
  // time_usec is a uint64 on the wire; found by the MAVLink fuzzer: 0xD800... us in nanoseconds
  // overflowed. Rejected and counted; the stream goes on.
  SampleBuilder b;
  ASSERT_TRUE(b.add(to_frame(highres(1000)), kMs).sample);
  for (const std::uint64_t t : {std::numeric_limits<std::uint64_t>::max(), std::uint64_t{0xD800000000000000},
                                std::uint64_t{4'000'000'000'000'001}}) {
    const auto r = b.add(to_frame(highres(t)), 2 * kMs);
    EXPECT_FALSE(r.sample);
    ASSERT_NE(r.rejected, nullptr);
    EXPECT_STREQ(r.rejected, "time_out_of_range");
  }
  EXPECT_EQ(b.rejections().at("time_out_of_range"), 3u);
  EXPECT_TRUE(b.add(to_frame(highres(4000)), 4 * kMs).sample);
  // A UNIX-epoch time of today is fine.
  SampleBuilder u;
  EXPECT_TRUE(u.add(to_frame(highres(1'797'000'000'000'000)), kMs).sample);
}

TEST(SampleBuilder, RejectsOutOfOrderAndDuplicatesAndRestartsAfterAReboot) {
  SampleBuilder b;
  EXPECT_TRUE(b.add(to_frame(highres(3000000)), 100 * kMs).sample);
  EXPECT_TRUE(b.add(to_frame(highres(3004000)), 104 * kMs).sample);
  EXPECT_STREQ(b.add(to_frame(highres(3004000)), 105 * kMs).rejected, "duplicate");
  EXPECT_STREQ(b.add(to_frame(highres(3002000)), 106 * kMs).rejected, "out_of_order");
  EXPECT_TRUE(b.add(to_frame(highres(3008000)), 108 * kMs).sample);
  // Autopilot reboot: time since boot starts again.
  auto r = b.add(to_frame(highres(2000)), 5000 * kMs);
  ASSERT_TRUE(r.sample);
  EXPECT_EQ(b.events().at("device_reset"), 1u);
  EXPECT_EQ(b.rejections().at("duplicate"), 1u);
  EXPECT_EQ(b.rejections().at("out_of_order"), 1u);
  EXPECT_NEAR(static_cast<double>(r.sample->stamp_ns), 5000.0 * kMs, 1.0 * kMs);
}

TEST(SampleBuilder, MapsDeviceTimeThroughTransportJitter) {
  // Arrivals = device time + 7 ms latency + exponential jitter; stamps must follow the device
  // clock (not arrival), never later than arrival.
  SampleBuilder b;
  std::mt19937 rng(3);
  std::exponential_distribution<double> jitter(1.0 / 2e-3);
  const std::int64_t host0 = 1'700'000'000LL * 1'000'000'000LL;
  double worst = 0;
  std::int64_t last = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::uint64_t dev_us = 1'000'000 + static_cast<std::uint64_t>(i) * 4000;
    const std::int64_t true_ns = host0 + static_cast<std::int64_t>(dev_us) * 1000;
    const std::int64_t arrival = true_ns + 7 * kMs + static_cast<std::int64_t>(jitter(rng) * 1e9);
    auto r = b.add(to_frame(highres(dev_us, 1.0f)), arrival);
    ASSERT_TRUE(r.sample);
    EXPECT_LE(r.sample->stamp_ns, arrival);
    EXPECT_GT(r.sample->stamp_ns, last);
    last = r.sample->stamp_ns;
    if (i > 500) worst = std::max(worst, std::abs(static_cast<double>(r.sample->stamp_ns - true_ns - 7 * kMs)));
  }
  EXPECT_LT(worst, 0.5 * kMs);  // jitter of milliseconds leaves well under a millisecond
}

TEST(SampleBuilder, WithoutArrivalTimesStampsFollowTheDeviceClock) {
  SampleBuilder b;
  b.set_synthetic_offset_ns(1000 * kMs);
  auto r1 = b.add(to_frame(highres(4000)), std::nullopt);
  auto r2 = b.add(to_frame(highres(8000)), std::nullopt);
  ASSERT_TRUE(r1.sample && r2.sample);
  EXPECT_EQ(r1.sample->stamp_ns, 1004 * kMs);
  EXPECT_EQ(r2.sample->stamp_ns, 1008 * kMs);
}

TEST(SampleBuilder, AutoSourcePrefersHighresImuAndFiltersOtherSystemsAndImus) {
  SampleBuilderConfig c;
  c.sysid = 1;
  SampleBuilder b(c);
  ScaledImu s;
  s.time_boot_ms = 1;
  EXPECT_TRUE(b.add(to_frame(s), kMs).sample);       // first type seen
  EXPECT_TRUE(b.add(to_frame(highres(2000)), 2 * kMs).sample);  // HIGHRES_IMU takes over
  s.time_boot_ms = 3;
  EXPECT_FALSE(b.add(to_frame(s), 3 * kMs).sample);
  EXPECT_EQ(b.events().at("other_source"), 1u);
  EXPECT_FALSE(b.add(to_frame(highres(4000), 0, 2), 4 * kMs).sample);  // system 2
  EXPECT_EQ(b.events().at("other_system"), 1u);
  auto imu2 = highres(5000);
  imu2.id = 1;
  EXPECT_FALSE(b.add(to_frame(imu2), 5 * kMs).sample);
  EXPECT_EQ(b.events().at("other_imu"), 1u);
  EXPECT_FALSE(b.add(to_frame(Heartbeat{}), 6 * kMs).sample);
  EXPECT_EQ(b.heartbeats(), 1u);
}
