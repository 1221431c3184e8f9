// Batcher: one message per read, split at the bound, sequence numbers without gaps.
#include "batcher.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace flydar::imu {
namespace {

msg::ImuSample sample(std::uint32_t seq) {
  msg::ImuSample s;
  s.seq(seq);
  s.device_time_us(1000u * seq);
  return s;
}

TEST(Batcher, OneBatchPerFlushWithTheSamplesInOrder) {
  std::vector<msg::ImuBatch> out;
  Batcher b([&](const msg::ImuBatch& m) { out.push_back(m); });
  b.flush();  // nothing read: nothing sent
  EXPECT_TRUE(out.empty());
  for (std::uint32_t i = 0; i < 5; ++i) b.add(sample(i));
  EXPECT_EQ(b.pending(), 5u);
  b.flush();
  for (std::uint32_t i = 5; i < 8; ++i) b.add(sample(i));
  b.flush();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].seq(), 0u);
  EXPECT_EQ(out[1].seq(), 1u);
  ASSERT_EQ(out[0].samples().size(), 5u);
  ASSERT_EQ(out[1].samples().size(), 3u);
  for (std::uint32_t i = 0; i < 5; ++i) EXPECT_EQ(out[0].samples()[i].seq(), i);
  EXPECT_EQ(out[1].samples()[0].seq(), 5u);
  EXPECT_EQ(out[1].samples()[2].device_time_us(), 7000u);
  EXPECT_EQ(b.pending(), 0u);
  EXPECT_EQ(b.batches(), 2u);
}

TEST(Batcher, ALongReadIsSplitAtTheBound) {
  std::vector<msg::ImuBatch> out;
  Batcher b([&](const msg::ImuBatch& m) { out.push_back(m); });
  const std::uint32_t n = 2 * msg::IMU_BATCH_MAX_SAMPLES + 3;
  for (std::uint32_t i = 0; i < n; ++i) b.add(sample(i));
  EXPECT_EQ(out.size(), 2u);  // full ones leave at once
  b.flush();
  ASSERT_EQ(out.size(), 3u);
  std::uint32_t next = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].seq(), k);
    EXPECT_LE(out[k].samples().size(), msg::IMU_BATCH_MAX_SAMPLES);
    for (const auto& s : out[k].samples()) EXPECT_EQ(s.seq(), next++);
  }
  EXPECT_EQ(next, n);
}

}  // namespace
}  // namespace flydar::imu
