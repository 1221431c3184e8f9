#include "flydar/ground/terminal_view.hpp"

#include <gtest/gtest.h>

namespace flydar::ground {
namespace {
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT0 = 1'765'000'000'000'000'000;

GroundView populated() {
  GroundView v;
  for (std::uint32_t i = 0; i < 50; ++i) {
    if (i == 10 || i == 11) continue;  // two lost
    RateSample r;
    r.seq = i;
    r.stamp_ns = kT0 + i * 10 * kMs;
    r.rate_hz = 7.1234;
    r.heading_rad = 3.14159265358979 / 2;
    r.heading_valid = true;
    r.state = EstimatorState::Tracking;
    v.on_rate(r, r.stamp_ns + 2 * kMs);
  }
  PoseSample p;
  p.x_m = 1.25;
  p.y_m = -3.5;
  p.loop_closed = true;
  v.on_pose(p, kT0);
  HealthSample h;
  h.service = "scan-assembler";
  h.level = HealthLevel::Warn;
  h.message = "rate not locked";
  v.on_health(h, kT0);
  return v;
}
}  // namespace

TEST(TerminalView, ScreenShowsTheStateAndFlagsProblems) {
  const GroundView v = populated();
  const std::string screen = render_screen(v.state(kT0 + 10'000 * kMs), {"ws://127.0.0.1:8765", "", false, true});
  EXPECT_EQ(screen.rfind("\x1b[H\x1b[2J", 0), 0u);
  EXPECT_NE(screen.find("7.1234 Hz"), std::string::npos) << screen;
  EXPECT_NE(screen.find("heading   90.0 deg"), std::string::npos) << screen;
  EXPECT_NE(screen.find("tracking"), std::string::npos);
  EXPECT_NE(screen.find("loop closures 1"), std::string::npos);
  EXPECT_NE(screen.find("SCAN      (nothing received)"), std::string::npos);
  EXPECT_NE(screen.find("scan-assembler"), std::string::npos);
  EXPECT_NE(screen.find("STALE"), std::string::npos);  // its Health is 10 s old
  EXPECT_NE(screen.find("rate not locked"), std::string::npos);
  EXPECT_NE(screen.find("ws://127.0.0.1:8765"), std::string::npos);
  EXPECT_NE(screen.find("synchronised clocks"), std::string::npos);
  // The rate row of the link table shows the two lost samples.
  const auto row = screen.find("  flydar/rate");
  ASSERT_NE(row, std::string::npos);
  const std::string line = screen.substr(row, screen.find('\n', row) - row);
  EXPECT_NE(line.find(" 48 "), std::string::npos) << line;  // received
  EXPECT_NE(line.find(" 2 "), std::string::npos) << line;   // lost
  EXPECT_EQ(screen.find("\x1b[3"), std::string::npos);      // no colours when off
}

TEST(TerminalView, ColoursOnlyWhenAsked) {
  const GroundView v = populated();
  const std::string screen = render_screen(v.state(kT0 + 10'000 * kMs), {"", "", true, false}, false);
  EXPECT_NE(screen.find("\x1b[31m"), std::string::npos);  // stale in red
  EXPECT_NE(screen.find("\x1b[33m"), std::string::npos);  // lost samples in yellow
  EXPECT_EQ(screen.find("\x1b[2J"), std::string::npos);
  EXPECT_EQ(screen.find("[s] snapshot"), std::string::npos);
}

TEST(TerminalView, StatusLineIsOneLine) {
  const GroundView v = populated();
  const std::string line = render_status_line(v.state(kT0 + 10'000 * kMs));
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_NE(line.find("rate 7.123 Hz tracking"), std::string::npos) << line;
  EXPECT_NE(line.find("pose (1.25, -3.50) 1 loops"), std::string::npos) << line;
  EXPECT_NE(line.find("lost rate 2 scan 0 pose 0"), std::string::npos) << line;
  EXPECT_NE(line.find("services 1 (1 STALE)"), std::string::npos) << line;
  EXPECT_NE(line.find("map -"), std::string::npos) << line;
}

}  // namespace flydar::ground
