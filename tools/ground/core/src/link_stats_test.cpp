#include "flydar/ground/link_stats.hpp"

#include <gtest/gtest.h>

namespace flydar::ground {
namespace {
constexpr std::int64_t kMs = 1'000'000;
}

TEST(SeqTracker, CountsGapsAsLoss) {
  SeqTracker t;
  for (std::uint32_t s : {100u, 101u, 102u, 105u, 106u, 110u}) t.on_seq(s);
  EXPECT_EQ(t.counts().received, 6u);
  EXPECT_EQ(t.counts().lost, 5u);  // 103, 104, 107, 108, 109
  EXPECT_NEAR(t.counts().loss_ratio(), 5.0 / 11.0, 1e-12);
  EXPECT_EQ(t.counts().late, 0u);
}

TEST(SeqTracker, LateJoinerStartsAnywhere) {
  SeqTracker t;
  t.on_seq(123456);
  t.on_seq(123457);
  EXPECT_EQ(t.counts().lost, 0u);
}

TEST(SeqTracker, ReorderedSampleTakesBackItsLoss) {
  SeqTracker t;
  for (std::uint32_t s : {1u, 2u, 4u, 3u, 5u}) t.on_seq(s);
  EXPECT_EQ(t.counts().lost, 0u);
  EXPECT_EQ(t.counts().late, 1u);
  t.on_seq(5);  // duplicate
  EXPECT_EQ(t.counts().late, 2u);
  EXPECT_EQ(t.counts().lost, 0u);
}

TEST(SeqTracker, PublisherRestartIsAResetNotLoss) {
  SeqTracker t(64);
  for (std::uint32_t s = 5000; s < 5010; ++s) t.on_seq(s);
  t.on_seq(0);
  t.on_seq(1);
  EXPECT_EQ(t.counts().resets, 1u);
  EXPECT_EQ(t.counts().lost, 0u);
}

TEST(SeqTracker, WrapsAroundAt32Bits) {
  SeqTracker t;
  t.on_seq(0xFFFFFFFEu);
  t.on_seq(0xFFFFFFFFu);
  t.on_seq(0u);
  t.on_seq(2u);
  EXPECT_EQ(t.counts().lost, 1u);
  EXPECT_EQ(t.counts().resets, 0u);
}

TEST(TopicMonitor, RateFromArrivals) {
  TopicMonitor m({.rate_window_s = 2.0, .latency_window = 100, .reorder_window = 64});
  const std::int64_t t0 = 1'000'000 * kMs;
  for (int i = 0; i < 100; ++i) m.on_sample(t0 + i * 10 * kMs, t0 + i * 10 * kMs, std::uint32_t(i));  // 100 Hz for 1 s
  const auto s = m.summary(t0 + 990 * kMs);
  EXPECT_NEAR(s.rate_hz, 100.0, 1e-6);
  EXPECT_EQ(s.received, 100u);
  EXPECT_NEAR(s.age_s, 0.0, 1e-9);
  // Silence: the rate decays, and is 0 once the window holds fewer than two arrivals.
  EXPECT_LT(m.summary(t0 + 1500 * kMs).rate_hz, 70.0);
  EXPECT_EQ(m.summary(t0 + 10'000 * kMs).rate_hz, 0.0);
  EXPECT_NEAR(m.summary(t0 + 10'000 * kMs).age_s, 9.01, 1e-9);
}

TEST(TopicMonitor, LatencyPercentilesFromStampToArrival) {
  TopicMonitor m({.rate_window_s = 2.0, .latency_window = 100, .reorder_window = 64});
  const std::int64_t t0 = 5'000'000 * kMs;
  for (int i = 0; i < 100; ++i) {
    const std::int64_t stamp = t0 + i * kMs;
    m.on_sample(stamp + (i + 1) * kMs, stamp, std::nullopt);  // latencies 1..100 ms
  }
  const auto s = m.summary(t0 + 300 * kMs);
  EXPECT_NEAR(s.latency_p50_ms, 50.0, 1.0);
  EXPECT_NEAR(s.latency_p99_ms, 99.0, 1.0);
  EXPECT_DOUBLE_EQ(s.latency_max_ms, 100.0);
  EXPECT_FALSE(s.has_seq);
  EXPECT_EQ(s.negative_latency, 0u);
}

TEST(TopicMonitor, LatencyWindowForgetsOldSamplesAndCountsNegativeOnes) {
  TopicMonitor m({.rate_window_s = 2.0, .latency_window = 10, .reorder_window = 64});
  const std::int64_t t0 = 5'000'000 * kMs;
  for (int i = 0; i < 50; ++i) m.on_sample(t0 + i * kMs + 500 * kMs, t0 + i * kMs, std::nullopt);  // 500 ms
  for (int i = 50; i < 60; ++i) m.on_sample(t0 + i * kMs - 2 * kMs, t0 + i * kMs, std::nullopt);   // a clock 2 ms ahead
  const auto s = m.summary(t0 + 100 * kMs);
  EXPECT_DOUBLE_EQ(s.latency_max_ms, -2.0);
  EXPECT_EQ(s.negative_latency, 10u);
}

}  // namespace flydar::ground
