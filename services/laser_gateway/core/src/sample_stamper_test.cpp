#include "flydar/laser_gateway/sample_stamper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace flydar::laser;
using flydar::kNsPerSec;

namespace {
constexpr std::int64_t kT0 = 1'700'000'000LL * kNsPerSec;
constexpr double kPeriodNs = 62'500.0;  // 16 kHz

IndexedSample sample(std::uint64_t index, std::uint64_t stream = 1, float range = 2.0f) {
  return {index, stream, Sample{range, 188, 0.0f}};
}

// Feeds `frames` ultra frames (96 samples); frame f's bytes arrive at the instant the next frame's
// first sample was measured (an ultra capsule waits for it) plus the frame's transmission time plus
// `extra_delay(f)`.
template <typename Delay>
std::vector<LaserBatch> run(SampleStamper& st, std::size_t frames, Delay extra_delay, double device_scale = 1.0,
                            std::uint64_t stream = 1, std::uint64_t skip_from = ~0ull, std::uint64_t skip_to = 0) {
  const double tx_ns = 132.0 * 10.0 / 256000.0 * 1e9;
  std::vector<LaserBatch> out;
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::uint64_t k = 0; k < 96; ++k) {
      const std::uint64_t i = f * 96 + k;
      if (i >= skip_from && i < skip_to) continue;
      st.add(sample(i, stream));
    }
    const double ready_ns = static_cast<double>(f * 96 + 96) * kPeriodNs * device_scale;
    st.acquired((f + 1) * 96, kT0 + static_cast<std::int64_t>(ready_ns + tx_ns + extra_delay(f)));
    for (auto& b : st.take_batches()) out.push_back(std::move(b));
  }
  st.flush();
  for (auto& b : st.take_batches()) out.push_back(std::move(b));
  return out;
}
}  // namespace

TEST(SampleStamper, TimesComeFromTheIndexNotFromArrival) {
  SampleStamper st;
  st.begin_stream(1, FrameFormat::CapsuleUltra);
  std::mt19937 rng(3);
  std::exponential_distribution<double> jitter(1.0 / 2e6);  // USB and scheduling delays, mean 2 ms
  const auto batches = run(st, 2000, [&](std::size_t f) { return f % 5 == 0 ? 0.0 : jitter(rng); });
  ASSERT_FALSE(batches.empty());
  double worst_us = 0.0;
  std::uint64_t expected_first = 0;
  for (std::size_t b = 0; b < batches.size(); ++b) {
    EXPECT_EQ(batches[b].seq, b);
    EXPECT_EQ(batches[b].first_index, expected_first);
    expected_first += batches[b].ranges_m.size();
    const double truth = static_cast<double>(kT0) + static_cast<double>(batches[b].first_index) * kPeriodNs;
    worst_us = std::max(worst_us, std::abs(static_cast<double>(batches[b].first_ns) - truth) / 1e3);
    EXPECT_NEAR(batches[b].sample_period_s, 62.5e-6, 62.5e-6 * 1e-4);
  }
  EXPECT_EQ(expected_first, 2000u * 96u);
  // The arrival jitter (milliseconds) does not reach the stamps: they follow the index.
  EXPECT_LT(worst_us, 20.0);
}

TEST(SampleStamper, FollowsADriftingDeviceClock) {
  SampleStamper st;
  st.begin_stream(1, FrameFormat::CapsuleUltra);
  // The device runs 200 ppm slow: its nominal 62.5 us is really 62.5125 us.
  const auto batches = run(st, 10000, [](std::size_t) { return 0.0; }, 1.0 + 200e-6);
  const LaserBatch& last = batches.back();
  const double truth = static_cast<double>(kT0) + static_cast<double>(last.first_index) * kPeriodNs * (1.0 + 200e-6);
  EXPECT_LT(std::abs(static_cast<double>(last.first_ns) - truth), 20e3);  // < 20 us after 60 s
  EXPECT_NEAR(last.sample_period_s / 62.5e-6, 1.0 + 200e-6, 20e-6);
}

TEST(SampleStamper, IndexGapStartsANewBatch) {
  StamperConfig c;
  c.batch_samples = 1000;
  SampleStamper st(c);
  st.begin_stream(1, FrameFormat::CapsuleUltra);
  const auto batches = run(st, 30, [](std::size_t) { return 0.0; }, 1.0, 1, 960, 1056);  // capsule 10 lost
  ASSERT_EQ(batches.size(), 3u);  // 0..959 | 1056..2055 | 2056..2879
  EXPECT_EQ(batches[0].first_index, 0u);
  EXPECT_EQ(batches[0].ranges_m.size(), 960u);
  EXPECT_EQ(batches[1].first_index, 1056u);
  EXPECT_EQ(st.stats().gaps, 1u);
  const double truth = static_cast<double>(kT0) + 1056.0 * kPeriodNs;
  EXPECT_LT(std::abs(static_cast<double>(batches[1].first_ns) - truth), 2e3);
}

TEST(SampleStamper, PartialBatchIsPublishedAfterTheDelay) {
  StamperConfig c;
  c.batch_samples = 400;
  c.max_batch_delay_s = 0.05;
  SampleStamper st(c);
  st.begin_stream(1, FrameFormat::Standard);
  for (std::uint64_t i = 0; i < 10; ++i) st.add(sample(i));
  st.acquired(10, kT0);
  st.poll(kT0 + 49'000'000);
  EXPECT_TRUE(st.take_batches().empty());
  st.poll(kT0 + 50'000'000);
  const auto b = st.take_batches();
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].ranges_m.size(), 10u);
}

TEST(SampleStamper, NewStreamRestartsTheMappingAndNeverMixesStreams) {
  StamperConfig c;
  c.batch_samples = 100;
  SampleStamper st(c);
  st.begin_stream(1, FrameFormat::Standard);
  for (std::uint64_t i = 0; i < 150; ++i) st.add(sample(i, 1));
  st.acquired(150, kT0 + 150 * 62'500);
  st.begin_stream(2, FrameFormat::Standard);
  for (std::uint64_t i = 0; i < 50; ++i) st.add(sample(i, 2, 3.0f));
  st.acquired(50, kT0 + 10 * kNsPerSec);
  st.flush();
  const auto b = st.take_batches();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_EQ(b[1].ranges_m.size(), 50u);
  EXPECT_EQ(b[1].ranges_m[0], 2.0f);
  EXPECT_EQ(b[2].ranges_m[0], 3.0f);
  EXPECT_EQ(b[2].first_index, 0u);
  // The second stream's samples end where its arrival says, not 10 s earlier.
  EXPECT_GT(b[2].first_ns, kT0 + 9 * kNsPerSec);
}

TEST(SampleStamper, NoReturnKeepsQualityZero) {
  SampleStamper st;
  st.begin_stream(1, FrameFormat::Standard);
  st.add({0, 1, Sample{0.0f, 50, 0.0f}});
  st.add({1, 1, Sample{1.5f, 50, 0.0f}});
  st.acquired(2, kT0);
  st.flush();
  const auto b = st.take_batches();
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].quality[0], 0);
  EXPECT_EQ(b[0].quality[1], 50);
}
