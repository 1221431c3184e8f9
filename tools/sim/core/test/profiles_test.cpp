#include "flydar/sim/profiles.hpp"

#include <gtest/gtest.h>

#include "flydar/common/config.hpp"
#include "test_util.hpp"

namespace flydar::sim {
namespace {

using testing::Scratch;

TEST(Csv, SkipsCommentsBlankLinesAndOneHeader) {
  Scratch s;
  const auto rows = read_numeric_csv(s.put("a.csv", "# comment\n\nt_s,rate_hz\n0,1.5\n  2.5 , 3\n# end\n"), 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][0], 2.5);
  EXPECT_EQ(rows[1][1], 3.0);
}

TEST(Csv, ErrorsNameFileAndLine) {
  Scratch s;
  auto expect_line = [&](const std::string& text, int line, std::size_t columns = 2) {
    try {
      read_numeric_csv(s.put("e.csv", text), columns);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find("e.csv"), std::string::npos);
    }
  };
  expect_line("t,r\n0,1\nx,2\n", 3);     // a second non-numeric line
  expect_line("0,1\n1,2,3\n", 2);        // wrong column count
  expect_line("0,1\n0,2\n", 2);          // time not increasing
  expect_line("0,1\n1,nan\n", 2);        // not finite
  expect_line("# nothing\n", 0);         // empty
  EXPECT_THROW(read_numeric_csv(s.path("missing.csv"), 2), ConfigError);
}

TEST(RateProfile, LinearWithStepsAndHolds) {
  const RateProfile p({{0, 0}, {10, 10}, {10, 3}, {20, 3}});
  EXPECT_EQ(p.at(-5), 0.0);
  EXPECT_EQ(p.at(5), 5.0);
  EXPECT_EQ(p.at(10), 3.0);  // a step: the later point wins at the step time
  EXPECT_EQ(p.at(15), 3.0);
  EXPECT_EQ(p.at(99), 3.0);
  EXPECT_EQ(p.end_s(), 20.0);
  EXPECT_THROW(RateProfile({{1, 0}, {0, 1}}), std::invalid_argument);
}

TEST(PathProfile, PassesThroughPointsSmoothlyAndStopsAtEnds) {
  const PathProfile p({{0, 0, 0}, {2, 1, 0}, {4, 1, 1}, {6, 2, 2}});
  for (const auto& q : p.points()) {
    EXPECT_NEAR((p.position(q.t_s) - Eigen::Vector2d(q.x_m, q.y_m)).norm(), 0.0, 1e-12);
  }
  Eigen::Vector2d x, v, a;
  p.at(0.0, x, v, a);
  EXPECT_EQ(v.norm(), 0.0);
  p.at(6.0, x, v, a);
  EXPECT_EQ(v.norm(), 0.0);
  // Velocity is continuous across a knot and matches the position's derivative.
  Eigen::Vector2d xl, vl, al, xr, vr, ar;
  p.at(2.0 - 1e-7, xl, vl, al);
  p.at(2.0 + 1e-7, xr, vr, ar);
  EXPECT_NEAR((vl - vr).norm(), 0.0, 1e-5);
  p.at(3.0, x, v, a);
  const Eigen::Vector2d fd = (p.position(3.0 + 1e-6) - p.position(3.0 - 1e-6)) / 2e-6;
  EXPECT_NEAR((fd - v).norm(), 0.0, 1e-6);
  Eigen::Vector2d x2, v2, a2;
  p.at(3.0 + 1e-6, x2, v2, a2);
  EXPECT_NEAR(((v2 - v) / 1e-6 - a).norm(), 0.0, 1e-3);
  EXPECT_GT(p.max_speed_m_s(), 0.5);
  EXPECT_THROW(PathProfile(std::vector<PathProfile::Point>{}), std::invalid_argument);
}

}  // namespace
}  // namespace flydar::sim
