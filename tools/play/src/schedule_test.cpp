#include "flydar/play/schedule.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace flydar::play {
namespace {

TEST(PlayWindow, OffsetsFromTheFirstMessage) {
  const auto w = play_window(1'000'000'000, 9'000'000'000, 1.5, 3.0);
  EXPECT_EQ(w.start_log_ns, 2'500'000'000u);
  EXPECT_EQ(w.end_log_ns, 4'000'000'000u);
  const auto all = play_window(1'000'000'000, 9'000'000'000, 0.0, -1.0);
  EXPECT_EQ(all.start_log_ns, 1'000'000'000u);
  EXPECT_EQ(all.end_log_ns, 9'000'000'000u);
  EXPECT_THROW(play_window(0, 1, -1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(play_window(0, 1, 2.0, 1.0), std::invalid_argument);
}

TEST(Schedule, ScalesLogTimeByTheRate) {
  const Schedule real(5'000, 100, 1.0);
  EXPECT_EQ(real.due_ns(5'000), 100);
  EXPECT_EQ(real.due_ns(6'000), 1'100);
  const Schedule twice(5'000, 100, 2.0);
  EXPECT_EQ(twice.due_ns(7'000), 1'100);
  const Schedule half(5'000, 0, 0.5);
  EXPECT_EQ(half.due_ns(6'000), 2'000);
  EXPECT_EQ(half.due_ns(4'000), -2'000);  // before the start: due at once
  EXPECT_THROW(Schedule(0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(Schedule(0, 0, -1.0), std::invalid_argument);
}

TEST(AckPacer, WaitsEveryHalfHistory) {
  AckPacer p(10);
  int waits = 0;
  for (int i = 0; i < 20; ++i) waits += p.wrote() ? 1 : 0;
  EXPECT_EQ(waits, 4);
  AckPacer one(1);
  EXPECT_TRUE(one.wrote());
  EXPECT_TRUE(one.wrote());
}

}  // namespace
}  // namespace flydar::play
