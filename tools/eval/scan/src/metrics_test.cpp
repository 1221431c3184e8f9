#include "flydar/eval_scan/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

using namespace flydar::eval_scan;
using flydar::kPi;
using flydar::kTwoPi;

namespace {
constexpr std::int64_t kT0 = 1'000'000'000;
constexpr std::int64_t kDt = 62'500;
// Truth of a beam spinning at 6 Hz from heading psi0, origin at (1, 2), every return 3 m away.
std::vector<TruthSample> spinning(std::size_t n, double psi0, double decl = 0.0) {
  std::vector<TruthSample> v;
  for (std::size_t k = 0; k < n; ++k) {
    TruthSample s;
    s.t_ns = kT0 + static_cast<std::int64_t>(k) * kDt;
    s.beam_heading_rad = flydar::wrap_2pi(psi0 + kTwoPi * 6.0 * static_cast<double>(k) * 62.5e-6);
    s.beam_angle_rad = flydar::compass_to_enu(s.beam_heading_rad);
    (void)decl;
    s.origin_x_m = 1.0;
    s.origin_y_m = 2.0;
    s.range_m = 3.0f;
    v.push_back(s);
  }
  return v;
}
flydar::scan::Scan scan_from(const std::vector<TruthSample>& truth, std::size_t from, std::size_t n, double angle_bias) {
  flydar::scan::Scan s;
  s.start_ns = truth[from].t_ns;
  s.end_ns = truth[from + n - 1].t_ns;
  for (std::size_t k = from; k < from + n; ++k) {
    s.angles_rad.push_back(static_cast<float>(truth[k].beam_angle_rad + angle_bias));
    s.ranges_m.push_back(truth[k].range_m);
    s.quality.push_back(100);
    s.time_offsets_s.push_back(static_cast<float>(flydar::ns_to_s(truth[k].t_ns - s.start_ns)));
  }
  return s;
}
}  // namespace

TEST(EvalScanMetrics, NorthCrossingsOfASpinningBeam) {
  const TruthIndex idx(spinning(16000, 1.0));
  // 6 Hz from heading 1 rad: first crossing after (2 pi - 1) / (12 pi) s, then every 1/6 s.
  ASSERT_EQ(idx.north_crossings().size(), 6u);
  const double first = (kTwoPi - 1.0) / (kTwoPi * 6.0);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(flydar::ns_to_s(idx.north_crossings()[i] - kT0), first + static_cast<double>(i) / 6.0, 1e-7);
  }
  flydar::scan::Scan s;
  s.cut_ns = idx.north_crossings()[2] + 250'000;
  const auto e = cut_error_s(s, idx.north_crossings());
  ASSERT_TRUE(e);
  EXPECT_NEAR(*e, 250e-6, 1e-9);
  s.cut_ns = kT0 - 1'000'000'000;
  EXPECT_FALSE(cut_error_s(s, idx.north_crossings()));
}

TEST(EvalScanMetrics, AngleErrorIsTheBiasAndWallDistanceIsExactForAPerfectScan) {
  const auto truth = spinning(4000, 0.0);
  const TruthIndex idx(truth);
  // The spin axis is the beam origin; the walls: a circle of radius 3 around it.
  const AxisAt axis = [](std::int64_t, double& x, double& y) {
    x = 1.0;
    y = 2.0;
  };
  const WallDistance wall = [](double x, double y) { return std::abs(std::hypot(x - 1.0, y - 2.0) - 3.0); };
  const auto perfect = scan_errors(scan_from(truth, 100, 2000, 0.0), idx, axis, wall, 0.0);
  EXPECT_EQ(perfect.points, 2000u);
  EXPECT_LT(rms(perfect.angle_error_rad), 1e-6);
  EXPECT_LT(rms(perfect.wall_distance_m), 1e-5);
  const auto biased = scan_errors(scan_from(truth, 100, 2000, 0.01), idx, axis, wall, 0.0);
  EXPECT_NEAR(rms(biased.angle_error_rad), 0.01, 1e-6);
  EXPECT_LT(rms(biased.wall_distance_m), 1e-5);  // a rotation slides points along the circle
}

TEST(EvalScanMetrics, DeclinationRotatesTheScanIntoTheMap) {
  // Magnetic angles are map angles + declination; a wall line x = 4 in the map.
  const double decl = 0.2;
  std::vector<TruthSample> truth;
  for (int k = 0; k < 200; ++k) {
    TruthSample s;
    s.t_ns = kT0 + k * kDt;
    const double map_angle = -0.3 + 0.003 * k;  // looking east at the wall x = 4 from (0, 0)
    s.beam_angle_rad = map_angle + decl;
    s.range_m = static_cast<float>(4.0 / std::cos(map_angle));
    truth.push_back(s);
  }
  const TruthIndex idx(truth);
  const AxisAt axis = [](std::int64_t, double& x, double& y) { x = y = 0.0; };
  const WallDistance wall = [](double x, double) { return std::abs(x - 4.0); };
  const auto e = scan_errors(scan_from(truth, 0, 200, 0.0), idx, axis, wall, decl);
  EXPECT_LT(rms(e.wall_distance_m), 1e-5);
  // Ignoring the declination would tilt the wall.
  const auto wrong = scan_errors(scan_from(truth, 0, 200, 0.0), idx, axis, wall, 0.0);
  EXPECT_GT(rms(wrong.wall_distance_m), 0.1);
}

TEST(EvalScanMetrics, UnmatchedAndFloorReturnsAreLeftOut) {
  auto truth = spinning(1000, 0.0);
  truth[500].floor_or_ceiling = true;
  const TruthIndex idx(truth);
  auto s = scan_from(truth, 400, 200, 0.0);
  s.time_offsets_s[10] += 0.01f;  // 10 ms off: no truth within 0.5 ms... still inside the record
  s.time_offsets_s[199] += 1.0f;  // far beyond the record
  const AxisAt axis = [](std::int64_t, double& x, double& y) {
    x = 1.0;
    y = 2.0;
  };
  const auto e = scan_errors(s, idx, axis, [](double, double) { return 0.0; }, 0.0);
  EXPECT_EQ(e.points, 200u);
  EXPECT_EQ(e.floor_or_ceiling, 1u);
  EXPECT_EQ(e.unmatched, 1u);
  EXPECT_EQ(e.angle_error_rad.size(), 198u);
}

TEST(EvalScanMetrics, Statistics) {
  EXPECT_DOUBLE_EQ(rms({3.0, 4.0}), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(mean({1.0, 2.0, 6.0}), 3.0);
  EXPECT_DOUBLE_EQ(percentile_of({5, 1, 3, 2, 4}, 0.5), 3.0);
  EXPECT_EQ(rms({}), 0.0);
}
