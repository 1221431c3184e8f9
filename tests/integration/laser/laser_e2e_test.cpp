// The laser path end to end in real time: the simulator's RPLIDAR byte stream on a pseudo-terminal
// -> flydar-laser-gateway -> flydar/laser -> flydar-scan-assembler (with rate ticks on flydar/rate)
// -> flydar/scan -> this test, which checks every revolution's point count and angles against the
// truth of every laser sample.
#include <gtest/gtest.h>

#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "live_rig.hpp"

using namespace flydar;

TEST(LaserEndToEnd, RevolutionsArriveWithTheRightPointsAndAngles) {
  const laser_e2e::RigResult r = laser_e2e::run_rig(8.0, 3.0);
  EXPECT_EQ(r.gateway_exit, 0) << r.gateway_log;
  EXPECT_EQ(r.assembler_exit, 0) << r.assembler_log;
  EXPECT_GT(r.bytes_to_device, 0u);
  // ~6 Hz for ~6 s after spin-up.
  ASSERT_GE(r.scans.size(), 25u) << r.gateway_log << r.assembler_log;
  const eval_scan::AxisAt axis = [&](std::int64_t t, double& x, double& y) { laser_e2e::axis_at(r, t, x, y); };
  std::vector<double> all_errors;
  for (std::size_t i = 0; i < r.scans.size(); ++i) {
    const scan::Scan& s = r.scans[i];
    // Every 16 kHz sample of the turn is in it: N = 16000 / rate (paper eq. 20).
    const double expected = 16000.0 / rad_s_to_hz(std::abs(s.mean_rate_rad_s));
    EXPECT_NEAR(static_cast<double>(s.size()), expected, 0.01 * expected + 2) << "revolution " << s.revolution;
    EXPECT_NEAR(s.angular_resolution_rad, kTwoPi / static_cast<double>(s.size()), 1e-12);
    if (i > 0) {
      EXPECT_GT(s.revolution, r.scans[i - 1].revolution);
    }
    const auto e = eval_scan::scan_errors(s, *r.truth, axis, [](double, double) { return 0.0; }, r.declination_rad);
    EXPECT_LT(e.unmatched, e.points / 100 + 1) << "revolution " << s.revolution;
    // With ideal rate ticks the angles follow the true beam to a fraction of a degree.
    EXPECT_LT(rad_to_deg(eval_scan::rms(e.angle_error_rad)), 0.5) << "revolution " << s.revolution;
    all_errors.insert(all_errors.end(), e.angle_error_rad.begin(), e.angle_error_rad.end());
  }
  std::printf("%zu scans; angle error %.3f deg RMS (mean %+.3f); CPU over %.0f s: gateway %.2f%%, assembler %.2f%% of one core\n",
              r.scans.size(), rad_to_deg(eval_scan::rms(all_errors)), rad_to_deg(eval_scan::mean(all_errors)), r.window_s, r.gateway_cpu_percent,
              r.assembler_cpu_percent);
}
