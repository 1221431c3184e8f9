// The shipped worlds load, are as large as the issue asks, and their survey paths stay in free
// space with margin, within the speed limit, and (office) close loops.
#include <gtest/gtest.h>

#include <cmath>

#include "flydar/common/config.hpp"
#include "flydar/sim/simulation.hpp"
#include "test_util.hpp"

namespace flydar::sim {
namespace {

struct Extent {
  double w, h;
};

Extent free_extent(const World& w) {
  const OccupancyMap& m = w.map();
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (int r = 0; r < m.height; ++r) {
    for (int c = 0; c < m.width; ++c) {
      if (m.at(c, r) != 0) continue;
      double x, y;
      m.cell_center(c, r, x, y);
      xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
  }
  return {xmax - xmin + m.resolution_m, ymax - ymin + m.resolution_m};
}

void check_path(const World& w, double clearance, double speed) {
  ASSERT_TRUE(w.survey_path());
  const PathProfile& p = *w.survey_path();
  EXPECT_LE(p.max_speed_m_s(0.01), speed);
  for (double t = p.start_s(); t <= p.end_s(); t += 0.1) {
    const Eigen::Vector2d x = p.position(t);
    ASSERT_FALSE(w.occupied_at(x.x(), x.y()));
    ASSERT_GE(w.clearance_m(x.x(), x.y(), 1.0), clearance) << "t = " << t << " at " << x.transpose();
  }
}

TEST(Worlds, LabIsAnEightBySixFlyingArea) {
  const auto w = World::load("lab");
  const Extent e = free_extent(*w);
  EXPECT_NEAR(e.w, 8.0, 0.1);
  EXPECT_NEAR(e.h, 6.0, 0.1);
  check_path(*w, 0.6, 0.5);
  EXPECT_GT(w->survey_path()->duration_s(), 60.0);
}

TEST(Worlds, OfficeIsLargeWithLoopsToClose) {
  const auto w = World::load("office");
  const Extent e = free_extent(*w);
  EXPECT_GE(e.w, 30.0);
  EXPECT_GE(e.h, 20.0);
  check_path(*w, 0.6, 0.5);
  // Loop closures: the path comes back within 0.5 m of where it was after travelling > 20 m.
  const PathProfile& p = *w->survey_path();
  std::vector<Eigen::Vector2d> pts;
  std::vector<double> along;
  double s = 0.0;
  for (double t = p.start_s(); t <= p.end_s(); t += 0.5) {
    const Eigen::Vector2d x = p.position(t);
    if (!pts.empty()) s += (x - pts.back()).norm();
    pts.push_back(x);
    along.push_back(s);
  }
  int closures = 0;
  for (std::size_t j = 0; j < pts.size(); ++j) {
    for (std::size_t i = 0; i < j; ++i) {
      if (along[j] - along[i] > 20.0 && (pts[j] - pts[i]).norm() < 0.5) {
        ++closures;
        break;
      }
    }
  }
  EXPECT_GT(closures, 20);  // revisited stretches (the ring's start, the right-hand loop)
  EXPECT_GT(s, 100.0);
}

TEST(Worlds, SurveyIsTheDefaultAndRunsInBothWorlds) {
  const SimConfig c;
  EXPECT_EQ(c.scenario, Scenario::Survey);
  EXPECT_EQ(c.world, "lab");
  for (const char* name : {"lab", "office"}) {
    SimConfig s = make_scenario("survey");
    EXPECT_NO_THROW(Simulation(s, World::load(name))) << name;
  }
}

TEST(Worlds, UnknownWorldIsAConfigError) {
  EXPECT_THROW(World::load("moon"), ConfigError);
  EXPECT_THROW(World::load("/nonexistent/map.yaml"), ConfigError);
}

}  // namespace
}  // namespace flydar::sim
