// The gyro clips at its full-scale range, or wraps to the opposite sign as ICM-206xx parts do.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../src/imu_model.hpp"
#include "flydar/sim/recording.hpp"
#include "test_util.hpp"

namespace flydar::sim {
namespace {

using testing::constant_spin;
using testing::Scratch;

TEST(GyroRange, CountsClipOrWrapAtFullScale) {
  bool f = false;
  EXPECT_EQ(GyroModel::range_limit(1000, 32767, GyroOverRange::Clip, f), 1000);
  EXPECT_FALSE(f);
  EXPECT_EQ(GyroModel::range_limit(40000, 32767, GyroOverRange::Clip, f), 32767);
  EXPECT_TRUE(f);
  EXPECT_EQ(GyroModel::range_limit(-40000, 32767, GyroOverRange::Clip, f), -32767);
  EXPECT_TRUE(f);
  // Two's-complement wrap of a 16-bit register.
  EXPECT_EQ(GyroModel::range_limit(32768, 32767, GyroOverRange::Invert, f), -32768);
  EXPECT_TRUE(f);  // lands at full scale: a driver sees it as clipped
  EXPECT_EQ(GyroModel::range_limit(34440, 32767, GyroOverRange::Invert, f), 34440 - 65536);
  EXPECT_FALSE(f);
  EXPECT_EQ(GyroModel::range_limit(-34440, 32767, GyroOverRange::Invert, f), 65536 - 34440);
  EXPECT_FALSE(f);
  EXPECT_EQ(GyroModel::range_limit(100, 32767, GyroOverRange::Invert, f), 100);
  EXPECT_FALSE(f);
}

struct GyroZ {
  double mean = 0.0;
  int clipped = 0;
  int n = 0;
};

GyroZ run(const SimConfig& c) {
  const Recording rec = simulate(c, testing::lab(), false);
  GyroZ g;
  for (const auto& m : rec.imu) {
    if (m.t_ns < c.start_ns + 500'000'000) continue;  // skip the first half second
    g.mean += m.gyro_rad_s.z();
    g.clipped += (m.gyro_clipping & 0x4) ? 1 : 0;
    ++g.n;
  }
  g.mean /= g.n;
  return g;
}

TEST(GyroRange, BelowRangeReadsTheRate) {
  Scratch s;
  const GyroZ g = run(constant_spin(s, 3.0, 1.5));
  EXPECT_NEAR(g.mean, 2 * std::numbers::pi * 3.0, 0.01);
  EXPECT_EQ(g.clipped, 0);
}

TEST(GyroRange, ClipsBeyondRange) {
  Scratch s;
  SimConfig c = constant_spin(s, 7.0, 1.5);
  const GyroZ g = run(c);
  const double full_scale = 32767 * c.gyro.lsb_dps * std::numbers::pi / 180.0;  // 34.87 rad/s
  EXPECT_NEAR(g.mean, full_scale, 1e-6);
  EXPECT_EQ(g.clipped, g.n);
}

TEST(GyroRange, InvertsBeyondRange) {
  Scratch s;
  SimConfig c = constant_spin(s, 7.0, 1.5);
  c.gyro.over_range = GyroOverRange::Invert;
  const GyroZ g = run(c);
  // 7 Hz = 2520 deg/s = 41,328 counts at 16.4 LSB/(deg/s); wrapped: 41,328 - 65,536 = -24,208 counts.
  const double counts = 2520.0 * 16.4 - 65536.0;
  EXPECT_NEAR(g.mean, counts / 16.4 * std::numbers::pi / 180.0, 0.01);
  EXPECT_LT(g.mean, 0.0);
  EXPECT_EQ(g.clipped, 0);  // a wrapped value does not look clipped
}

TEST(GyroRange, NoiseMatchesDensity) {
  Scratch s;
  SimConfig c = constant_spin(s, 0.0, 5.0);
  c.gyro.bias_walk_dps_rts = 0.0;
  const Recording rec = simulate(c, testing::lab(), false);
  double mean = 0, m2 = 0;
  int n = 0;
  for (const auto& m : rec.imu) {
    const double x = m.gyro_rad_s.x();
    ++n;
    const double d = x - mean;
    mean += d / n;
    m2 += d * (x - mean);
  }
  // Mean of 5 raw samples at 1 kHz, each sigma = ND sqrt(1000): sigma = ND sqrt(200).
  const double expected = 0.01 * std::sqrt(200.0) * std::numbers::pi / 180.0;
  EXPECT_NEAR(std::sqrt(m2 / (n - 1)), expected, 0.1 * expected);
}

}  // namespace
}  // namespace flydar::sim
