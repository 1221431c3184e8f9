#include "flydar/sim/pacing.hpp"

#include <gtest/gtest.h>

namespace flydar::sim {
namespace {

TEST(BytePacer, BytesLeaveAtTheBaudRate) {
  BytePacer p(256000);  // 10 bits per byte: 39,062.5 ns
  const std::vector<std::uint8_t> five{1, 2, 3, 4, 5};
  p.push(1000, five);
  std::vector<std::uint8_t> out;
  p.pop_due(1000 + 39062, out);
  EXPECT_TRUE(out.empty());
  p.pop_due(1000 + 39063, out);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{1}));
  p.pop_due(1000 + 5 * 39063, out);
  EXPECT_EQ(out.size(), 5u);
  // A second burst queues behind the first only while the line is busy.
  p.push(1'000'000, five);
  EXPECT_EQ(p.next_due_ns(), 1'000'000 + 39063);
  EXPECT_EQ(p.queued(), 5u);
}

TEST(BytePacer, BacklogIsBoundedAndCounted) {
  BytePacer p(9600, 10);
  std::vector<std::uint8_t> many(25, 7);
  p.push(0, many);
  EXPECT_EQ(p.queued(), 10u);
  EXPECT_EQ(p.dropped(), 15u);
  BytePacer unlimited(0);
  unlimited.push(5, many);
  std::vector<std::uint8_t> out;
  unlimited.pop_due(5, out);
  EXPECT_EQ(out.size(), 25u);
}

}  // namespace
}  // namespace flydar::sim
