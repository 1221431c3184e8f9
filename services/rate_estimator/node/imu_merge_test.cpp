// ImuMerge: samples arriving on flydar/imu and in flydar/imu_batch are fed once, in order.
#include "imu_merge.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "flydar/dds/convert.hpp"

namespace flydar::rate {
namespace {

msg::ImuSample sample(std::uint32_t seq, std::int64_t stamp_ns) {
  msg::ImuSample m;
  m.seq(seq);
  m.stamp(dds::to_msg_time(stamp_ns));
  return m;
}
constexpr std::int64_t kT0 = 1'700'000'000'000'000'000LL;
constexpr std::int64_t kMs = 1'000'000;

TEST(ImuMerge, EachSampleOnceWhicheverTopicBringsItFirst) {
  ImuMerge merge;
  std::vector<std::uint32_t> fed;
  auto offer = [&](std::uint32_t seq) {
    if (merge.accept(sample(seq, kT0 + seq * kMs))) fed.push_back(seq);
  };
  // flydar/imu brings 0..2, then a batch 0..4 (0..2 again), then flydar/imu 3..4 again, 5.
  for (std::uint32_t s : {0u, 1u, 2u}) offer(s);
  for (std::uint32_t s : {0u, 1u, 2u, 3u, 4u}) offer(s);
  for (std::uint32_t s : {3u, 4u, 5u}) offer(s);
  EXPECT_EQ(fed, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(merge.duplicates(), 5u);
}

TEST(ImuMerge, OneTopicAloneIsFedUnchangedGapsIncluded) {
  ImuMerge merge;
  std::uint64_t fed = 0;
  for (std::uint32_t s : {10u, 11u, 13u, 20u}) fed += merge.accept(sample(s, kT0 + s * kMs)) ? 1 : 0;
  EXPECT_EQ(fed, 4u);  // a gap is the estimator's to see, not this filter's to hide
  EXPECT_EQ(merge.duplicates(), 0u);
}

TEST(ImuMerge, ARestartedGatewayCountingFromZeroIsNew) {
  ImuMerge merge;
  EXPECT_TRUE(merge.accept(sample(5000, kT0)));
  EXPECT_TRUE(merge.accept(sample(0, kT0 + 1500 * kMs)));  // restarted: seq 0, later stamp
  EXPECT_TRUE(merge.accept(sample(1, kT0 + 1501 * kMs)));
  EXPECT_FALSE(merge.accept(sample(1, kT0 + 1501 * kMs)));  // and its duplicates still dropped
  EXPECT_EQ(merge.duplicates(), 1u);
}

TEST(ImuMerge, ARestartedGatewayWithAnEarlierClockIsNewToo) {
  ImuMerge merge;
  EXPECT_TRUE(merge.accept(sample(90'000, kT0)));
  // Restarted after the host clock was stepped back: seq 0, an earlier stamp. Far behind the
  // newest seq, so no duplicate (those are never older than the topics' history).
  EXPECT_TRUE(merge.accept(sample(0, kT0 - 3000 * kMs)));
  EXPECT_TRUE(merge.accept(sample(1, kT0 - 2999 * kMs)));
  EXPECT_FALSE(merge.accept(sample(0, kT0 - 3000 * kMs)));
}

}  // namespace
}  // namespace flydar::rate
