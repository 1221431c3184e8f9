#include "flydar/scan_assembler/revolution_cutter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"

using namespace flydar::scan;
using flydar::kTwoPi;

namespace {
constexpr std::int64_t kT0 = 1'000'000'000;
constexpr std::int64_t kDt = 62'500;  // 16 kHz

// Feeds samples k = 0 .. n-1 at kT0 + k kDt with heading(t_s).
void feed(RevolutionCutter& c, std::size_t n, const std::function<double(double)>& heading, std::uint64_t segment = 1,
          std::size_t from = 0) {
  for (std::size_t k = from; k < from + n; ++k) {
    const std::int64_t t = kT0 + static_cast<std::int64_t>(k) * kDt;
    const double ts = flydar::ns_to_s(t - kT0);
    c.add({t, heading(ts), 0.0, segment, 1.0f, 100});
  }
}
}  // namespace

TEST(RevolutionCutter, ConstantRateCutsAtEveryNorthCrossing) {
  RevolutionCutter c;
  const double w = kTwoPi * 5.0;  // 5 Hz: a turn every 200 ms = 3200 samples
  feed(c, 16000, [&](double t) { return 0.1 + w * t; });
  const auto revs = c.take_completed();
  ASSERT_EQ(revs.size(), 4u);  // crossings at ~0.1968 + 0.2 k s; the last one stays open
  for (std::size_t i = 0; i < revs.size(); ++i) {
    const double cross_s = (kTwoPi * static_cast<double>(i + 1) - 0.1) / w;
    EXPECT_NEAR(static_cast<double>(revs[i].cut_ns - kT0) * 1e-9, cross_s, 1e-9);
    EXPECT_NEAR(static_cast<double>(revs[i].end_cut_ns - kT0) * 1e-9, cross_s + 0.2, 1e-9);
    EXPECT_EQ(revs[i].direction, 1);
    EXPECT_EQ(revs[i].samples.size(), 3200u);
    EXPECT_EQ(revs[i].number, i + 1);
    // Every sample lies in [cut, end_cut).
    EXPECT_GE(revs[i].samples.front().t_ns, revs[i].cut_ns);
    EXPECT_LT(revs[i].samples.back().t_ns, revs[i].end_cut_ns);
  }
  EXPECT_EQ(c.dropped_samples().at("partial_revolution"), static_cast<std::uint64_t>(std::ceil(
                                                               (kTwoPi - 0.1) / w / 62.5e-6)));
}

TEST(RevolutionCutter, RateChangeAcrossTheCrossing) {
  // 6 Hz until t1, then 9 Hz: the heading is continuous with a kink at t1, placed just before
  // the first north crossing, in the same sample interval or one before it.
  for (const double lead_s : {20e-6, 50e-6, 100e-6, 1e-3}) {
    const double w1 = kTwoPi * 6.0, w2 = kTwoPi * 9.0;
    const double t_cross_6hz = 0.150010;
    const double psi0 = kTwoPi - w1 * t_cross_6hz;
    const double t1 = t_cross_6hz - lead_s;
    auto heading = [&](double t) { return t < t1 ? psi0 + w1 * t : psi0 + w1 * t1 + w2 * (t - t1); };
    RevolutionCutter c;
    feed(c, 16000, heading);
    const auto revs = c.take_completed();
    ASSERT_GE(revs.size(), 2u);
    const double expected_cut = t1 + (kTwoPi - (psi0 + w1 * t1)) / w2;
    // The crossing is interpolated linearly between the samples around it: within a small
    // fraction of their 62.5 us spacing of the true instant even with the kink between them.
    EXPECT_NEAR(static_cast<double>(revs[0].cut_ns - kT0) * 1e-9, expected_cut, 3e-6) << lead_s;
    // Every sample sits in the right revolution: heading in [2 pi, 4 pi) for the first one.
    for (const auto& s : revs[0].samples) {
      ASSERT_GE(s.heading_rad, kTwoPi);
      ASSERT_LT(s.heading_rad, 2 * kTwoPi);
    }
    // One 9 Hz turn.
    EXPECT_NEAR(static_cast<double>(revs[0].end_cut_ns - revs[0].cut_ns) * 1e-9, 1.0 / 9.0, 3e-6);
  }
}

TEST(RevolutionCutter, ReversedSpinCutsGoingDown) {
  RevolutionCutter c;
  const double w = -kTwoPi * 8.0;
  feed(c, 16000, [&](double t) { return 3.0 + w * t; });
  const auto revs = c.take_completed();
  ASSERT_EQ(revs.size(), 7u);
  for (const auto& r : revs) {
    EXPECT_EQ(r.direction, -1);
    EXPECT_NEAR(static_cast<double>(r.end_cut_ns - r.cut_ns) * 1e-9, 0.125, 1e-9);
    EXPECT_EQ(r.samples.size(), 2000u);
  }
}

TEST(RevolutionCutter, HeadingReversalDropsTheRevolution) {
  // Up through north, then back down through it before completing the turn.
  RevolutionCutter c;
  auto heading = [](double t) { return kTwoPi - 0.5 + 10.0 * t - 20.0 * t * t; };  // peaks at t = 0.25
  feed(c, 9600, heading);  // up through north at 0.055 s, back down at 0.445 s
  EXPECT_TRUE(c.take_completed().empty());
  EXPECT_EQ(c.dropped_revolutions().at("direction_change"), 1u);
  EXPECT_EQ(c.crossings(), 2u);
}

TEST(RevolutionCutter, LaserGapSegmentChangeAndUnknownHeadingDrop) {
  const double w = kTwoPi * 6.0;
  auto heading = [&](double t) { return w * t; };
  RevolutionCutter c;
  feed(c, 4000, heading);            // crossing at 1/6 s = sample 2667: one revolution open
  feed(c, 4000, heading, 1, 4400);   // 25 ms hole
  EXPECT_EQ(c.dropped_revolutions().at("laser_gap"), 1u);
  feed(c, 8000, heading, 2, 8400);   // the heading track started a new segment
  EXPECT_EQ(c.dropped_revolutions().at("rate_gap"), 1u);
  c.unknown(kT0 + 16400 * kDt, "rate_timeout");
  EXPECT_EQ(c.dropped_revolutions().at("rate_timeout"), 1u);
  // The open revolution (samples 16000 .. 16399) and the unknown sample itself.
  EXPECT_EQ(c.dropped_samples().at("rate_timeout"), 401u);
  const auto revs = c.take_completed();
  // 2/6 -> 3/6 s in the first segment (between the hole and the segment change), then 4/6 -> 5/6
  // and 5/6 -> 6/6 s in the second.
  ASSERT_EQ(revs.size(), 3u);
  for (const auto& r : revs) EXPECT_NEAR(static_cast<double>(r.end_cut_ns - r.cut_ns) * 1e-9, 1.0 / 6.0, 1e-6);
}

TEST(RevolutionCutter, TooSlowIsDropped) {
  CutterConfig config;
  config.max_duration_s = 0.5;
  RevolutionCutter c(config);
  const double w = kTwoPi * 1.5;  // 0.67 s per turn
  feed(c, 48000, [&](double t) { return w * t - 0.1; });
  EXPECT_TRUE(c.take_completed().empty());
  EXPECT_GE(c.dropped_revolutions().at("too_slow"), 3u);
}
