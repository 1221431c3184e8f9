#include "flydar/scan_assembler/scan_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flydar/common/frames.hpp"

using namespace flydar::scan;
using flydar::kPi;
using flydar::kTwoPi;

namespace {
constexpr std::int64_t kT0 = 5'000'000'000;
// A revolution cut at heading 2 pi at kT0, samples every 62.5 us with the given headings.
Revolution revolution(const std::vector<double>& headings, const std::vector<double>& rates, float range = 2.0f) {
  Revolution r;
  r.cut_ns = kT0;
  r.end_cut_ns = kT0 + static_cast<std::int64_t>(headings.size()) * 62'500;
  r.cut_heading_rad = kTwoPi;
  r.number = 7;
  for (std::size_t k = 0; k < headings.size(); ++k) {
    r.samples.push_back({kT0 + 31'250 + static_cast<std::int64_t>(k) * 62'500, headings[k], rates[k], 1, range, 100});
  }
  return r;
}
}  // namespace

TEST(ScanGeometry, PerSampleAnglesArePiOver2MinusTheHeading) {
  const Revolution r = revolution({kTwoPi + 0.0, kTwoPi + 1.0, kTwoPi + 3.0, kTwoPi + 5.0}, {30, 30, 30, 30});
  const Scan s = make_scan(r, {});
  ASSERT_EQ(s.size(), 4u);
  EXPECT_FLOAT_EQ(s.angles_rad[0], static_cast<float>(kPi / 2));
  EXPECT_FLOAT_EQ(s.angles_rad[1], static_cast<float>(kPi / 2 - 1.0));
  EXPECT_FLOAT_EQ(s.angles_rad[2], static_cast<float>(kPi / 2 - 3.0));
  EXPECT_FLOAT_EQ(s.angles_rad[3], static_cast<float>(kPi / 2 - 5.0 + kTwoPi));  // wrapped into (-pi, pi]
  EXPECT_EQ(s.revolution, 7u);
  EXPECT_DOUBLE_EQ(s.angular_resolution_rad, kTwoPi / 4);
  EXPECT_DOUBLE_EQ(s.mean_rate_rad_s, 30.0);
  EXPECT_EQ(s.start_ns, kT0 + 31'250);
  EXPECT_FLOAT_EQ(s.time_offsets_s[3], 3 * 62.5e-6f);
}

TEST(ScanGeometry, PaperModeSpreadsPointsAtTheMeanRate) {
  // Headings that do not follow the mean rate: the paper's angles ignore them.
  const Revolution r = revolution({kTwoPi + 0.1, kTwoPi + 0.5, kTwoPi + 0.6}, {10, 20, 30});
  AssemblerConfig c;
  c.angle_mode = AngleMode::Paper;
  const Scan s = make_scan(r, c);
  const double w = 20.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double t = (31'250.0 + 62'500.0 * static_cast<double>(k)) * 1e-9;
    EXPECT_NEAR(s.angles_rad[k], kPi / 2 - w * t, 1e-6) << k;
  }
  EXPECT_EQ(s.angle_mode, AngleMode::Paper);
}

TEST(ScanGeometry, RangeLimitsAndNoReturnsAreKeptAsZeros) {
  Revolution r = revolution({kTwoPi, kTwoPi + 1, kTwoPi + 2, kTwoPi + 3}, {1, 1, 1, 1});
  r.samples[0].range_m = 0.05f;  // below 0.15
  r.samples[1].range_m = 0.0f;   // no return
  r.samples[1].quality = 0;
  r.samples[2].range_m = 40.0f;  // above 25
  GeometryCounts counts;
  const Scan s = make_scan(r, {}, &counts);
  ASSERT_EQ(s.size(), 4u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(s.ranges_m[k], 0.0f);
    EXPECT_EQ(s.quality[k], 0);
  }
  EXPECT_FLOAT_EQ(s.angles_rad[1], static_cast<float>(kPi / 2 - 1.0));  // the beam direction is kept
  EXPECT_EQ(s.ranges_m[3], 2.0f);
  EXPECT_EQ(counts.out_of_range, 2u);
  EXPECT_EQ(counts.no_return, 1u);
  EXPECT_EQ(counts.points, 1u);
}

TEST(ScanGeometry, MountingOffsetMovesPointsToTheSpinAxis) {
  // Body heading north (beam heading 0 with yaw 0): laser 0.10 m forward, 0.05 m right, range 2 m.
  // Forward is north (0, 1), right is east (1, 0): the laser is at (0.05, 0.10); the point at
  // (0.05, 2.10).
  AssemblerConfig c;
  c.mount_x_m = 0.10;
  c.mount_y_m = 0.05;
  const Scan s = make_scan(revolution({kTwoPi}, {30}), c);
  EXPECT_NEAR(s.ranges_m[0], std::hypot(0.05, 2.10), 1e-6);
  EXPECT_NEAR(s.angles_rad[0], std::atan2(2.10, 0.05), 1e-6);

  // Body heading east (pi/2), beam yawed 90 degrees right of body +x: the beam points south.
  // Forward is east (1, 0), right is south (0, -1): laser at (0.10, -0.05); point (0.10, -2.05).
  c.mount_yaw_rad = kPi / 2;
  const Scan t = make_scan(revolution({kTwoPi + kPi / 2 + kPi / 2}, {30}), c);
  EXPECT_NEAR(t.ranges_m[0], std::hypot(0.10, 2.05), 1e-6);
  EXPECT_NEAR(t.angles_rad[0], std::atan2(-2.05, 0.10), 1e-6);
}
