#include "flydar/rate_estimator/tick_driver.hpp"

#include <gtest/gtest.h>

using namespace flydar::rate;

namespace {
// Records what it is asked.
class Probe final : public Estimator {
 public:
  Method method() const override { return Method::Own; }
  RateOutput tick(std::int64_t t) override {
    RateOutput o;
    o.t_ns = t;
    o.rate_rad_s = static_cast<double>(last_);
    return o;
  }
  void reset() override { ++resets; }
  int resets = 0;

 protected:
  void add_screened(const ImuInput& s) override { last_ = s.t_ns; }

 private:
  std::int64_t last_ = 0;
};
}  // namespace

TEST(TickDriver, TicksOnTheAbsoluteGridAfterTheSamplesThatCoverThem) {
  Probe p;
  TickDriver d(p, 200.0);  // 5 ms
  std::vector<RateOutput> out;
  auto sink = [&](const RateOutput& o) { out.push_back(o); };
  for (std::int64_t t = 1'003'000'000; t < 1'100'000'000; t += 4'000'000) {  // 250 Hz, off-grid
    ImuInput s;
    s.t_ns = t;
    d.add(s, sink);
  }
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.front().t_ns, 1'005'000'000);
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_EQ(out[i].t_ns - out[i - 1].t_ns, 5'000'000);
  // Each tick was computed after a sample at or beyond it (and less than one IMU period after).
  for (const auto& o : out) {
    EXPECT_GE(static_cast<std::int64_t>(o.rate_rad_s), o.t_ns);
    EXPECT_LT(static_cast<std::int64_t>(o.rate_rad_s) - o.t_ns, 4'000'000);
  }
}

TEST(TickDriver, SkipsRatherThanBurstsAfterALongGap) {
  Probe p;
  TickDriver d(p, 100.0, 2.0);
  int n = 0;
  auto sink = [&](const RateOutput&) { ++n; };
  ImuInput s;
  s.t_ns = 1'000'000'000;
  d.add(s, sink);
  s.t_ns += 60'000'000'000;  // a minute later
  d.add(s, sink);
  EXPECT_LE(n, 3);
  EXPECT_GT(d.ticks_skipped(), 5000u);
}

TEST(TickDriver, RejectedSamplesProduceNoTicks) {
  Probe p;
  TickDriver d(p, 100.0);
  int n = 0;
  auto sink = [&](const RateOutput&) { ++n; };
  ImuInput s;
  s.t_ns = 1'000'000'000;
  d.add(s, sink);
  const int after_first = n;
  s.t_ns = 999'000'000;  // back in time
  d.add(s, sink);
  EXPECT_EQ(n, after_first);
  EXPECT_EQ(p.rejections().at("out_of_order"), 1u);
}

TEST(TickDriver, RestartsItsGridWhenTheClockGoesBack) {
  // The estimator accepts a sample far back in time (its time reset, e.g. an upstream restart
  // with another host-clock offset): the ticks must follow the new clock at once.
  Probe p;
  TickDriver d(p, 200.0);
  std::vector<RateOutput> out;
  auto sink = [&](const RateOutput& o) { out.push_back(o); };
  ImuInput s;
  for (s.t_ns = 10'000'000'000; s.t_ns < 11'000'000'000; s.t_ns += 4'000'000) d.add(s, sink);
  const std::size_t before = out.size();
  for (s.t_ns = 5'000'000'000; s.t_ns < 5'100'000'000; s.t_ns += 4'000'000) d.add(s, sink);
  EXPECT_EQ(d.regrids(), 1u);
  ASSERT_GT(out.size(), before + 15);
  EXPECT_GE(out[before].t_ns, 5'000'000'000);
  EXPECT_LT(out[before].t_ns, 5'010'000'000);
}
