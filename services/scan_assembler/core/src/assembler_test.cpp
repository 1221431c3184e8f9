#include "flydar/scan_assembler/assembler.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flydar/common/frames.hpp"
#include "flydar/scan_assembler/testing/synthetic.hpp"

using namespace flydar::scan;
using flydar::kNsPerMs;
using flydar::kPi;
using flydar::kTwoPi;
namespace t = flydar::scan::testing;

namespace {
// Interleaves rate ticks and laser blocks by time; rate ticks arrive `rate_delay_s` late.
std::vector<Scan> run(ScanAssembler& a, const std::vector<RateSample>& ticks, const t::LaserBlocks& laser,
                      double rate_delay_s = 0.0) {
  std::vector<Scan> out;
  std::size_t r = 0;
  for (std::size_t b = 0; b < laser.size(); ++b) {
    const std::int64_t now = laser.first_ns[b];
    while (r < ticks.size() && ticks[r].t_ns + flydar::s_to_ns(rate_delay_s) <= now) a.add_rate(ticks[r++]);
    a.add_laser(laser.block(b));
    for (auto& s : a.take_scans()) out.push_back(std::move(s));
  }
  while (r < ticks.size()) a.add_rate(ticks[r++]);
  a.finish();
  for (auto& s : a.take_scans()) out.push_back(std::move(s));
  return out;
}

double angle_error(double a, double b) { return std::abs(flydar::wrap_pi(a - b)); }

// Largest angle error of a scan's points against the true beam direction.
double worst_angle_error(const Scan& s, const t::SpinProfile& p) {
  double worst = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::int64_t tk = s.start_ns + flydar::s_to_ns(s.time_offsets_s[k]);
    worst = std::max(worst, angle_error(s.angles_rad[k], kPi / 2 - p.heading(tk)));
  }
  return worst;
}
}  // namespace

TEST(ScanAssembler, ConstantRateGivesExactAnglesAndPointCounts) {
  t::SpinProfile p;  // 6 Hz
  const auto ticks = t::rate_ticks(p, 3.0, 500.0);
  const auto laser = t::laser_blocks(p, 2.9, 16000.0, 400, 0.01);
  ScanAssembler a;
  const auto scans = run(a, ticks, laser);
  ASSERT_GE(scans.size(), 16u);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const Scan& s = scans[i];
    // 16000 / 6 = 2666.7 samples per turn.
    EXPECT_TRUE(s.size() == 2666u || s.size() == 2667u) << s.size();
    // The cut is where the true heading crosses north.
    const double psi_cut = p.heading(s.cut_ns);
    EXPECT_NEAR(std::remainder(psi_cut, kTwoPi), 0.0, 1e-6);
    EXPECT_NEAR(flydar::ns_to_s(s.end_cut_ns - s.cut_ns), 1.0 / 6.0, 1e-8);
    EXPECT_NEAR(s.mean_rate_rad_s, p.rate0_rad_s, 1e-9);
    EXPECT_DOUBLE_EQ(s.angular_resolution_rad, kTwoPi / static_cast<double>(s.size()));
    EXPECT_LT(worst_angle_error(s, p), 2e-6);  // float angles
    // The first point is just east of north going clockwise: angle just below pi/2.
    EXPECT_NEAR(s.angles_rad.front(), kPi / 2, p.rate0_rad_s * 62.5e-6 + 1e-6);
    if (i > 0) {
      EXPECT_EQ(s.revolution, scans[i - 1].revolution + 1);
    }
  }
  const auto st = a.stats();
  EXPECT_EQ(st.scans_out, scans.size());
  EXPECT_EQ(st.dropped_revolutions.count("rate_timeout"), 0u);
  EXPECT_EQ(st.laser_in, st.points_out + st.dropped_samples.at("partial_revolution") + st.dropped_samples.at("end_of_input"));
}

TEST(ScanAssembler, PaperModeMatchesPerSampleAtConstantRate) {
  t::SpinProfile p;
  const auto ticks = t::rate_ticks(p, 2.0, 500.0);
  const auto laser = t::laser_blocks(p, 1.9, 16000.0, 400, 0.01);
  AssemblerConfig c;
  c.angle_mode = AngleMode::Paper;
  ScanAssembler a(c);
  const auto scans = run(a, ticks, laser);
  ASSERT_GE(scans.size(), 10u);
  for (const Scan& s : scans) {
    EXPECT_EQ(s.angle_mode, AngleMode::Paper);
    EXPECT_LT(worst_angle_error(s, p), 5e-6);
  }
}

TEST(ScanAssembler, DuringSpinUpPerSampleStaysExactAndPaperDrifts) {
  t::SpinProfile p;
  p.rate0_rad_s = flydar::hz_to_rad_s(5.0);
  p.accel_rad_s2 = flydar::hz_to_rad_s(3.0);  // +3 Hz per second, as in a climb
  const auto ticks = t::rate_ticks(p, 2.0, 500.0);
  const auto laser = t::laser_blocks(p, 1.9, 16000.0, 400, 0.01);
  ScanAssembler per_sample;
  AssemblerConfig c;
  c.angle_mode = AngleMode::Paper;
  ScanAssembler paper(c);
  const auto a = run(per_sample, ticks, laser);
  const auto b = run(paper, ticks, laser);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 10u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT(worst_angle_error(a[i], p), 2e-6);
    // Rate grows by ~3 Hz x T over a turn of T: the even spread is wrong by ~ a T^2 / 8 mid-turn.
    const double T = flydar::ns_to_s(a[i].end_cut_ns - a[i].cut_ns);
    EXPECT_GT(worst_angle_error(b[i], p), 0.5 * p.accel_rad_s2 * T * T / 8.0);
  }
}

TEST(ScanAssembler, ReversedSpinGivesCounterClockwiseScans) {
  t::SpinProfile p;
  p.rate0_rad_s = -flydar::hz_to_rad_s(7.0);
  const auto scans = [&] {
    ScanAssembler a;
    return run(a, t::rate_ticks(p, 2.0, 400.0), t::laser_blocks(p, 1.9, 16000.0, 400, 0.01));
  }();
  ASSERT_GE(scans.size(), 11u);
  for (const Scan& s : scans) {
    EXPECT_EQ(s.direction, -1);
    EXPECT_LT(worst_angle_error(s, p), 2e-6);
    EXPECT_LT(s.mean_rate_rad_s, 0.0);
    // Angles increase (CCW) through the scan.
    EXPECT_GT(flydar::wrap_pi(s.angles_rad[100] - s.angles_rad[0]), 0.0);
  }
}

TEST(ScanAssembler, LateRateIsWaitedFor) {
  t::SpinProfile p;
  const auto ticks = t::rate_ticks(p, 2.0, 200.0);
  const auto laser = t::laser_blocks(p, 1.9, 16000.0, 400, 0.01);
  ScanAssembler a;
  const auto scans = run(a, ticks, laser, 0.12);  // each tick arrives 120 ms after its instant
  EXPECT_GE(scans.size(), 10u);
  const auto st = a.stats();
  EXPECT_EQ(st.dropped_revolutions.count("rate_timeout"), 0u);
  for (const Scan& s : scans) EXPECT_LT(worst_angle_error(s, p), 2e-6);
}

TEST(ScanAssembler, MissingRateDropsRevolutionsWithAReasonAndRecovers) {
  t::SpinProfile p;
  auto ticks = t::rate_ticks(p, 4.0, 200.0);
  // No rate ticks between 1.0 and 2.0 s.
  ticks.erase(std::remove_if(ticks.begin(), ticks.end(),
                             [&](const RateSample& r) {
                               const double ts = p.t(r.t_ns);
                               return ts > 1.0 && ts < 2.0;
                             }),
              ticks.end());
  const auto laser = t::laser_blocks(p, 3.9, 16000.0, 400, 0.01);
  ScanAssembler a;
  std::vector<Scan> scans;
  std::size_t r = 0;
  std::size_t max_pending = 0;
  for (std::size_t b = 0; b < laser.size(); ++b) {
    while (r < ticks.size() && ticks[r].t_ns <= laser.first_ns[b]) a.add_rate(ticks[r++]);
    a.add_laser(laser.block(b));
    max_pending = std::max<std::size_t>(max_pending, a.stats().pending);
    for (auto& s : a.take_scans()) scans.push_back(std::move(s));
  }
  const auto st = a.stats();
  EXPECT_GE(st.dropped_revolutions.at("rate_timeout"), 1u);
  EXPECT_GT(st.dropped_samples.at("rate_timeout"), 10000u);
  // Pending samples stay bounded by the wait (0.2 s of laser = 3200 samples, plus one block).
  EXPECT_LE(max_pending, 3600u);
  // Scans before the gap and again after it (no scan spans the gap).
  bool before = false, after = false;
  for (const Scan& s : scans) {
    EXPECT_TRUE(p.t(s.end_cut_ns) < 1.0 || p.t(s.cut_ns) > 2.0);
    before |= p.t(s.end_cut_ns) < 1.0;
    after |= p.t(s.cut_ns) > 2.0;
    EXPECT_LT(worst_angle_error(s, p), 2e-6);
  }
  EXPECT_TRUE(before);
  EXPECT_TRUE(after);
}

TEST(ScanAssembler, EstimatorRestartAndLossOfLockDropOnlyTheAffectedRevolutions) {
  t::SpinProfile p;
  auto ticks = t::rate_ticks(p, 3.0, 200.0);
  for (auto& r : ticks) {
    const double ts = p.t(r.t_ns);
    if (ts > 0.8 && ts < 0.9) r.state = RateState::Lost;  // lost lock for 100 ms
    if (ts > 1.6) r.seq -= 300;                           // restarted at 1.6 s
  }
  const auto laser = t::laser_blocks(p, 2.9, 16000.0, 400, 0.01);
  ScanAssembler a;
  const auto scans = run(a, ticks, laser);
  const auto st = a.stats();
  EXPECT_EQ(st.dropped_revolutions.at("rate_not_tracking"), 1u);
  EXPECT_EQ(st.dropped_revolutions.at("rate_restart"), 1u);
  EXPECT_GE(scans.size(), 11u);  // 17 turns, minus the partial first, the two affected, the restart's partial
  for (const Scan& s : scans) EXPECT_LT(worst_angle_error(s, p), 2e-6);
}

TEST(ScanAssembler, MountingYawMovesTheCutToTheBeamsNorth) {
  t::SpinProfile p;
  AssemblerConfig c;
  c.mount_yaw_rad = 0.5;  // beam 0.5 rad clockwise of body +x
  ScanAssembler a(c);
  const auto scans = run(a, t::rate_ticks(p, 2.0, 500.0), t::laser_blocks(p, 1.9, 16000.0, 400, 0.01));
  ASSERT_FALSE(scans.empty());
  for (const Scan& s : scans) {
    EXPECT_NEAR(std::remainder(p.heading(s.cut_ns) + 0.5, kTwoPi), 0.0, 1e-6);
    const std::int64_t t10 = s.start_ns + flydar::s_to_ns(s.time_offsets_s[10]);
    EXPECT_LT(angle_error(s.angles_rad[10], kPi / 2 - (p.heading(t10) + 0.5)), 2e-6);
  }
}

TEST(ScanAssembler, BadLaserInputIsRejectedAndCounted) {
  t::SpinProfile p;
  ScanAssembler a;
  for (const auto& r : t::rate_ticks(p, 1.0, 200.0)) a.add_rate(r);
  std::vector<float> ranges(10, 1.0f);
  std::vector<std::uint8_t> quality(9, 100);
  LaserBlock b;
  b.first_ns = p.t0_ns + 100 * kNsPerMs;
  b.sample_period_s = 62.5e-6;
  b.ranges_m = ranges;
  b.quality = quality;
  a.add_laser(b);  // sizes differ
  quality.push_back(100);
  b.quality = quality;
  b.sample_period_s = std::nan("");
  a.add_laser(b);
  b.sample_period_s = 62.5e-6;
  a.add_laser(b);
  a.add_laser(b);  // the same instants again
  const auto st = a.stats();
  EXPECT_EQ(st.rejected.at("laser_malformed_block"), 10u);
  EXPECT_EQ(st.rejected.at("laser_bad_period"), 10u);
  EXPECT_EQ(st.rejected.at("laser_time_not_increasing"), 10u);
}
