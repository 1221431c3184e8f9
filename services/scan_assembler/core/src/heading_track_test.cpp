#include "flydar/scan_assembler/heading_track.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flydar/scan_assembler/testing/synthetic.hpp"

using namespace flydar::scan;
using flydar::kNsPerMs;
using flydar::kTwoPi;
using Status = HeadingTrack::Query::Status;
namespace t = flydar::scan::testing;

namespace {
HeadingTrack fill(const t::SpinProfile& p, double duration_s, double tick_hz, TrackConfig config = {}) {
  HeadingTrack track(config);
  for (const RateSample& r : t::rate_ticks(p, duration_s, tick_hz)) {
    EXPECT_EQ(track.add(r), HeadingTrack::AddResult::Accepted);
  }
  return track;
}
// Unwrapped headings agree up to a whole number of turns fixed at the track's start.
double turns_offset(const HeadingTrack& track, const t::SpinProfile& p, std::int64_t t_ns) {
  return std::round((track.at(t_ns).heading_rad - p.heading(t_ns)) / kTwoPi);
}
}  // namespace

TEST(HeadingTrack, ConstantRateIsExactBetweenTicksAndThroughNorth) {
  t::SpinProfile p;
  const HeadingTrack track = fill(p, 1.0, 200.0);
  const double k = turns_offset(track, p, p.t0_ns);
  for (std::int64_t dt = 0; dt < 990 * kNsPerMs; dt += 333'333) {
    const auto q = track.at(p.t0_ns + dt);
    ASSERT_EQ(q.status, Status::Ok);
    ASSERT_NEAR(q.heading_rad, p.heading(p.t0_ns + dt) + k * kTwoPi, 1e-9) << dt;
    ASSERT_NEAR(q.rate_rad_s, p.rate0_rad_s, 1e-12);
  }
}

TEST(HeadingTrack, ConstantAccelerationIsExact) {
  // Cubic Hermite reproduces a quadratic heading exactly when the slopes are the true rates.
  t::SpinProfile p;
  p.accel_rad_s2 = flydar::hz_to_rad_s(4.0);  // 4 Hz/s: a climb's spin-up
  const HeadingTrack track = fill(p, 1.0, 100.0);
  const double k = turns_offset(track, p, p.t0_ns);
  for (std::int64_t dt = 0; dt < 990 * kNsPerMs; dt += 777'777) {
    const auto q = track.at(p.t0_ns + dt);
    ASSERT_EQ(q.status, Status::Ok);
    ASSERT_NEAR(q.heading_rad, p.heading(p.t0_ns + dt) + k * kTwoPi, 1e-9);
    ASSERT_NEAR(q.rate_rad_s, p.rate(p.t0_ns + dt), 1e-9);
  }
}

TEST(HeadingTrack, SparseTicksUnwrapWithTheRate) {
  // 11 Hz spin ticked at 20 Hz: 198 degrees per tick, more than half a turn.
  t::SpinProfile p;
  p.rate0_rad_s = flydar::hz_to_rad_s(11.0);
  TrackConfig c;
  c.max_gap_s = 0.1;
  const HeadingTrack track = fill(p, 2.0, 20.0, c);
  const double k = turns_offset(track, p, p.t0_ns);
  const auto q = track.at(p.t0_ns + 1'512 * kNsPerMs);
  ASSERT_EQ(q.status, Status::Ok);
  EXPECT_NEAR(q.heading_rad, p.heading(p.t0_ns + 1'512 * kNsPerMs) + k * kTwoPi, 1e-9);
}

TEST(HeadingTrack, ReversedSpin) {
  t::SpinProfile p;
  p.rate0_rad_s = -flydar::hz_to_rad_s(7.0);
  const HeadingTrack track = fill(p, 1.0, 250.0);
  const double k = turns_offset(track, p, p.t0_ns);
  for (std::int64_t dt = 0; dt < 990 * kNsPerMs; dt += 1'234'567) {
    ASSERT_NEAR(track.at(p.t0_ns + dt).heading_rad, p.heading(p.t0_ns + dt) + k * kTwoPi, 1e-9);
  }
  EXPECT_LT(track.at(p.t0_ns + 500 * kNsPerMs).heading_rad, track.at(p.t0_ns).heading_rad);
}

TEST(HeadingTrack, WaitsBeyondTheNewestTickOrExtrapolates) {
  t::SpinProfile p;
  const HeadingTrack track = fill(p, 0.1, 200.0);  // last tick at +100 ms
  EXPECT_EQ(track.at(p.t0_ns + 101 * kNsPerMs).status, Status::Wait);
  const auto q = track.at(p.t0_ns + 105 * kNsPerMs, 0.01);
  ASSERT_EQ(q.status, Status::Ok);
  const double k = turns_offset(track, p, p.t0_ns);
  EXPECT_NEAR(q.heading_rad, p.heading(p.t0_ns + 105 * kNsPerMs) + k * kTwoPi, 1e-9);
  EXPECT_EQ(track.at(p.t0_ns + 115 * kNsPerMs, 0.01).status, Status::Wait);
  EXPECT_EQ(track.at(p.t0_ns - 1).status, Status::Unresolvable);
}

TEST(HeadingTrack, BreaksAreNotInterpolatedAcross) {
  t::SpinProfile p;
  auto ticks = t::rate_ticks(p, 1.0, 100.0);
  ticks[20].state = RateState::Lost;          // not usable
  ticks.erase(ticks.begin() + 50, ticks.begin() + 58);  // 90 ms gap
  for (auto& r : ticks) {
    if (r.seq >= 80) r.seq -= 80;            // the estimator restarted at tick 80
  }
  HeadingTrack track;
  std::vector<std::string> reasons;
  for (const auto& r : ticks) {
    track.add(r);
    if (!track.last_reason().empty()) reasons.push_back(track.last_reason());
  }
  EXPECT_EQ(reasons, (std::vector<std::string>{"rate_not_tracking", "rate_restart"}));
  auto at_ms = [&](double ms) { return track.at(p.t0_ns + static_cast<std::int64_t>(ms * 1e6)); };
  // Tick 20 (200 ms) was not usable: nothing between ticks 19 and 21 can be interpolated.
  EXPECT_EQ(at_ms(185).status, Status::Ok);
  EXPECT_EQ(at_ms(195).status, Status::Unresolvable);
  EXPECT_STREQ(at_ms(195).reason, "rate_not_tracking");
  EXPECT_EQ(at_ms(205).status, Status::Unresolvable);
  EXPECT_EQ(at_ms(215).status, Status::Ok);
  EXPECT_EQ(at_ms(530).status, Status::Unresolvable);
  EXPECT_STREQ(at_ms(530).reason, "rate_gap");
  EXPECT_EQ(at_ms(795).status, Status::Unresolvable);
  EXPECT_STREQ(at_ms(795).reason, "rate_restart");
  EXPECT_EQ(at_ms(805).status, Status::Ok);
  EXPECT_NE(at_ms(805).segment, at_ms(785).segment);
}

TEST(HeadingTrack, RejectsTimeGoingBackAndNonFiniteValues) {
  HeadingTrack track;
  RateSample r;
  r.t_ns = 1000;
  EXPECT_EQ(track.add(r), HeadingTrack::AddResult::Accepted);
  EXPECT_EQ(track.add(r), HeadingTrack::AddResult::Rejected);
  EXPECT_EQ(track.last_reason(), "rate_time_not_increasing");
  r.t_ns = 2000;
  r.rate_rad_s = std::nan("");
  EXPECT_EQ(track.add(r), HeadingTrack::AddResult::Rejected);
  EXPECT_EQ(track.last_reason(), "rate_not_finite");
}

TEST(HeadingTrack, HistoryIsBounded) {
  t::SpinProfile p;
  TrackConfig c;
  c.history_s = 0.5;
  const HeadingTrack track = fill(p, 10.0, 1000.0, c);
  EXPECT_LE(track.size(), 502u);
  const auto q = track.at(p.t0_ns + 1'000 * kNsPerMs);
  EXPECT_EQ(q.status, Status::Unresolvable);
  EXPECT_STREQ(q.reason, "laser_late");
}
