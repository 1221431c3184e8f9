// Host clock jumps, with injected stamps. Flydar's host clock (host_now_ns) is CLOCK_MONOTONIC
// plus the UTC offset read at process start, so a running process never sees the wall clock
// step; a process started after a step (a restarted gateway) stamps with the new offset, and
// everything downstream sees its stamps jump by the step. These tests jump the stamps by +-5 s
// in the middle of a run and require that nothing crashes or stalls: the clock mapper keeps
// mapping (never later than arrival, following the new clock), and the rate estimator's ticks
// resume and re-lock within 2 s of sample time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "flydar/common/time.hpp"
#include "flydar/rate_estimator/quadrature_tracker.hpp"
#include "flydar/rate_estimator/tick_driver.hpp"
#include "synthetic.hpp"

namespace flydar {
namespace {

constexpr std::int64_t kStepNs = 5 * kNsPerSec;

class HostClockJump : public ::testing::TestWithParam<std::int64_t> {};

TEST_P(HostClockJump, ClockMapperFollowsTheNewHostClock) {
  const std::int64_t step = GetParam();
  ClockMapper mapper;
  std::int64_t dev = 30 * kNsPerSec, host = 1'700'000'000 * kNsPerSec;
  std::int64_t last_error = 0;
  double worst_after_s = 0.0;  // last time after the jump with an error over 1 ms
  for (int i = 0; i < 200 * 40; ++i) {  // 40 s at 200 Hz, jump at 10 s
    dev += 5 * kNsPerMs;
    host += 5 * kNsPerMs;
    if (i == 200 * 10) host += step;
    const std::int64_t arrival = host + 300 * kNsPerUs + (i % 5) * 100 * kNsPerUs;  // latency and jitter
    const std::int64_t mapped = mapper.update(dev, arrival);
    ASSERT_LE(mapped, arrival) << "sample " << i;
    last_error = mapped - host;
    if (i > 200 * 10 && std::llabs(last_error) > kNsPerMs) worst_after_s = (i - 200 * 10) / 200.0;
  }
  std::printf("host clock step %+.0f s: mapper error > 1 ms for %.2f s after it, final error %.3f ms\n",
              ns_to_s(step), worst_after_s, static_cast<double>(last_error) * 1e-6);
  EXPECT_LT(std::llabs(last_error), kNsPerMs);
  // The fit window is window_buckets * bucket_s (20 s): the mapping follows within it.
  const ClockMapper::Config c;
  EXPECT_LE(worst_after_s, c.window_buckets * c.bucket_s + 1.0);
}

TEST_P(HostClockJump, RateEstimatorTicksAndRelocksWithinTwoSeconds) {
  const std::int64_t step = GetParam();
  rate::testing::SyntheticConfig c;
  c.command = {{0.0, 6.0}};
  c.duration_s = 25;
  const auto run = rate::testing::generate(c);
  rate::QuadratureTracker est;
  rate::TickDriver driver(est, 200.0);
  const std::int64_t jump_at = run.samples.front().t_ns + 10 * kNsPerSec;
  bool jumped = false;
  std::int64_t first_tick_after = -1, first_tracking_after = -1, jump_t = 0;
  std::size_t ticks_after = 0;
  for (rate::ImuInput s : run.samples) {
    const bool after = s.t_ns >= jump_at;
    if (after) s.t_ns += step;
    if (after && !jumped) {
      jumped = true;
      jump_t = s.t_ns;
    }
    driver.add(s, [&](const rate::RateOutput& o) {
      if (!jumped) return;
      ++ticks_after;
      // The first tick on the new clock (a forward jump may first flush the old grid's ticks).
      if (first_tick_after < 0 && o.t_ns >= jump_t - 5 * kNsPerMs) first_tick_after = o.t_ns;
      if (first_tracking_after < 0 && o.state == rate::State::Tracking && o.t_ns > jump_t) {
        first_tracking_after = o.t_ns;
      }
    });
  }
  ASSERT_TRUE(jumped);
  ASSERT_GE(first_tick_after, 0) << "no tick at all after the jump";
  ASSERT_GE(first_tracking_after, 0) << "never tracking again after the jump";
  const double tick_resume_s = ns_to_s(first_tick_after - jump_t);
  const double relock_s = ns_to_s(first_tracking_after - jump_t);
  std::printf("host clock step %+.0f s: ticks resume after %.3f s, tracking after %.3f s, %zu ticks after\n",
              ns_to_s(step), tick_resume_s, relock_s, ticks_after);
  EXPECT_LT(tick_resume_s, 0.1);
  EXPECT_LT(relock_s, 2.0);
  // 15 s of samples after the jump at 200 Hz: nearly every tick is there.
  EXPECT_GT(ticks_after, static_cast<std::size_t>(200 * 14));
}

INSTANTIATE_TEST_SUITE_P(Steps, HostClockJump, ::testing::Values(kStepNs, -kStepNs),
                         [](const auto& p) { return p.param > 0 ? std::string("Forward") : std::string("Backward"); });

}  // namespace
}  // namespace flydar
