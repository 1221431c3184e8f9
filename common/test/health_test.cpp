#include "flydar/common/health.hpp"

#include <gtest/gtest.h>

TEST(Health, CountsByReasonAndTotals) {
  flydar::HealthCounters h;
  h.in(5);
  h.out(3);
  h.reject("nan");
  h.reject("nan");
  h.reject("out_of_order");
  h.drop("queue_full", 4);
  const auto s = h.totals();
  EXPECT_EQ(s.samples_in, 5u);
  EXPECT_EQ(s.samples_out, 3u);
  EXPECT_EQ(s.rejected, 3u);
  EXPECT_EQ(s.rejected_by_reason.at("nan"), 2u);
  EXPECT_EQ(s.dropped_by_reason.at("queue_full"), 4u);
}

TEST(Health, LatencyPercentilesPerPeriod) {
  flydar::HealthCounters h;
  for (int i = 1; i <= 100; ++i) h.latency_s(i * 1e-3);
  auto s = h.snapshot_and_reset_period();
  EXPECT_DOUBLE_EQ(s.latency_p50_ms, 50.0);
  EXPECT_DOUBLE_EQ(s.latency_p99_ms, 99.0);
  EXPECT_DOUBLE_EQ(s.latency_max_ms, 100.0);
  EXPECT_EQ(s.latency_count, 100u);
  s = h.snapshot_and_reset_period();
  EXPECT_EQ(s.latency_count, 0u);
  EXPECT_EQ(s.latency_p50_ms, 0.0);
}

TEST(Health, ReservoirStaysBoundedAndRepresentative) {
  flydar::HealthCounters h;
  for (int i = 0; i < 100000; ++i) h.latency_s((i % 1000) * 1e-6);  // uniform 0..0.999 ms
  const auto s = h.snapshot_and_reset_period();
  EXPECT_EQ(s.latency_count, 100000u);
  EXPECT_NEAR(s.latency_p50_ms, 0.5, 0.05);
}

TEST(Health, PercentileNearestRank) {
  std::vector<double> v{5, 1, 3};
  EXPECT_EQ(flydar::percentile(v, 0.5), 3);
  EXPECT_EQ(flydar::percentile(v, 1.0), 5);
  std::vector<double> e;
  EXPECT_EQ(flydar::percentile(e, 0.5), 0);
}
