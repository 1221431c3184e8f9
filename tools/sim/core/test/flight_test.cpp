// Spin and flight: first-order rate response, heading as the integral of rate, scenario
// profiles, and rejection of flights that hit walls or fly too fast.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/sim/recording.hpp"
#include "test_util.hpp"

namespace flydar::sim {
namespace {

using testing::Scratch;

double t_of(const TruthState& s, const SimConfig& c) { return ns_to_s(s.t_ns - c.start_ns); }

TEST(Flight, RigStaircaseFollowsFirstOrderResponse) {
  SimConfig c = make_scenario("rig");
  c.laser.enabled = false;
  c.duration_s = c.rig.settle_s + 3 * c.rig.step_s;
  const Recording rec = simulate(c, testing::lab(), false);
  const double tau = c.rig.time_constant_s;
  const double f0 = c.rig.first_hz, f1 = c.rig.first_hz + (c.rig.last_hz - c.rig.first_hz) / (c.rig.steps - 1);
  int checked = 0;
  for (const auto& s : rec.truth) {
    const double t = t_of(s, c);
    // Second step: from f0 (settled after 8 s = 20 tau) to f1.
    const double since = t - (c.rig.settle_s + c.rig.step_s);
    if (since > 0.01 && since < c.rig.step_s - 0.01) {
      const double expected = f1 + (f0 - f1) * std::exp(-since / tau);
      ASSERT_NEAR(s.rate_hz, expected, 1e-4) << "t = " << t;
      EXPECT_EQ(s.rate_command_hz, f1);
      ++checked;
    }
    EXPECT_EQ(s.position_m, rec.truth.front().position_m);  // the rig does not move
  }
  EXPECT_GT(checked, 1000);
  EXPECT_NEAR(f1, 3.0 + 8.0 / 14.0, 1e-12);
}

TEST(Flight, HeadingIsTheIntegralOfRate) {
  SimConfig c = make_scenario("hover");
  c.duration_s = 30.0;
  const Recording rec = simulate(c, testing::lab(), false);
  double integral = rec.truth.front().heading_rad;
  double max_err = 0.0;
  double unwrapped = integral;
  for (std::size_t i = 1; i < rec.truth.size(); ++i) {
    const auto& a = rec.truth[i - 1];
    const auto& b = rec.truth[i];
    const double dt = ns_to_s(b.t_ns - a.t_ns);
    integral += 0.5 * (a.rate_rad_s + b.rate_rad_s) * dt;
    unwrapped += wrap_pi(b.heading_rad - a.heading_rad);
    max_err = std::max(max_err, std::abs(integral - unwrapped));
  }
  // Trapezoid over 5 ms of a rate that is piecewise linear in 1 ms steps.
  EXPECT_LT(max_err, 1e-3);
  EXPECT_GT(unwrapped - rec.truth.front().heading_rad, 2 * std::numbers::pi * 100);  // > 100 revolutions
}

TEST(Flight, HoverTakesOffHoversAndLands) {
  SimConfig c = make_scenario("hover");
  const Recording rec = simulate(c, testing::lab(), false);
  const FlightConfig& f = c.flight;
  const double hover_start = f.idle_s + f.spinup_s + f.climb_s;
  const double hover_end = hover_start + f.hover_s;
  double max_speed = 0, rate_sum = 0, rate_sq = 0;
  int n = 0;
  for (const auto& s : rec.truth) {
    const double t = t_of(s, c);
    max_speed = std::max(max_speed, s.velocity_m_s.norm());
    if (t < f.idle_s) {
      EXPECT_EQ(s.rate_hz, 0.0);
      EXPECT_FALSE(s.airborne);
      EXPECT_NEAR(s.position_m.z(), f.ground_height_m, 1e-12);
    }
    if (t > hover_start + 2 && t < hover_end) {
      EXPECT_NEAR(s.position_m.z(), f.altitude_m, 1e-9);
      EXPECT_TRUE(s.airborne);
      rate_sum += s.rate_hz;
      rate_sq += s.rate_hz * s.rate_hz;
      ++n;
    }
  }
  const double mean = rate_sum / n;
  const double rms = std::sqrt(rate_sq / n - mean * mean);
  EXPECT_NEAR(mean, f.hover_rate_hz, 0.05);
  EXPECT_GT(rms, 0.02);   // pilot-like throttle noise is there ...
  EXPECT_LT(rms, 0.15);   // ... and small
  EXPECT_LE(max_speed, f.max_speed_m_s);
  EXPECT_FALSE(rec.truth.back().airborne);
  EXPECT_NEAR(rec.truth.back().position_m.z(), f.ground_height_m, 1e-9);
  EXPECT_LT(rec.truth.back().rate_hz, 0.05);
}

TEST(Flight, SurveyFollowsTheWorldsPath) {
  SimConfig c = make_scenario("survey");
  const auto world = testing::lab();
  const Recording rec = simulate(c, world, false);
  const PathProfile& path = *world->survey_path();
  const double offset = c.flight.idle_s + c.flight.spinup_s + c.flight.climb_s - path.start_s();
  for (std::size_t i = 0; i < rec.truth.size(); i += 50) {
    const auto& s = rec.truth[i];
    const Eigen::Vector2d p = path.position(t_of(s, c) - offset);
    EXPECT_NEAR((s.position_m.head<2>() - p).norm(), 0.0, 1e-3);
  }
}

TEST(Flight, TiltWobbleIsSmallAndVisibleInTheGyro) {
  SimConfig c = make_scenario("hover");
  c.duration_s = 20.0;
  const Recording rec = simulate(c, testing::lab(), false);
  double max_tilt = 0, gx2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < rec.truth.size(); ++i) {
    const auto& s = rec.truth[i];
    if (!s.airborne) continue;
    max_tilt = std::max(max_tilt, std::hypot(s.roll_rad, s.pitch_rad));
    gx2 += std::pow(rec.imu[std::min(i, rec.imu.size() - 1)].gyro_rad_s.x(), 2);
    ++n;
  }
  EXPECT_GT(rad_to_deg(max_tilt), 0.5);
  EXPECT_LT(rad_to_deg(max_tilt), 8.0);
  EXPECT_GT(std::sqrt(gx2 / n), 0.005);  // rad/s: the wobble's rate, far above the noise
}

TEST(Flight, RejectsPathsThroughWallsOrTooFast) {
  Scratch s;
  SimConfig c = make_scenario("survey");
  c.flight.path_csv = s.put("wall.csv", "0,1.5,1.5\n30,4.0,3.0\n");  // ends inside the table
  EXPECT_THROW(Simulation(c, testing::lab()), std::invalid_argument);
  c.flight.path_csv = s.put("close.csv", "0,1.5,1.5\n30,1.5,0.5\n");  // 0.5 m from the south wall
  try {
    Simulation sim(c, testing::lab());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("path_clearance_m"), std::string::npos) << e.what();
  }
  c.flight.path_csv = s.put("fast.csv", "0,1.5,1.5\n5,6.5,1.5\n");  // 1 m/s
  try {
    Simulation sim(c, testing::lab());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_speed_m_s"), std::string::npos) << e.what();
  }
  c.flight.path_csv = s.put("ok.csv", "0,1.5,1.5\n20,6.5,1.5\n");  // 0.25 m/s mean
  EXPECT_NO_THROW(Simulation(c, testing::lab()));
}

TEST(Flight, CustomRateProfileAndPath) {
  Scratch s;
  SimConfig c = make_scenario("custom");
  c.flight.rate_csv = s.put("r.csv", "# ramp\nt_s,rate_hz\n0,0\n10,10\n");
  c.flight.path_csv = s.put("p.csv", "0,2,2\n10,4,2\n");
  c.flight.rate_time_constant_s = 0.05;
  const Recording rec = simulate(c, testing::lab(), false);
  const auto& last = rec.truth.back();
  EXPECT_NEAR(ns_to_s(last.t_ns - c.start_ns), 10.0, 1e-9);
  EXPECT_NEAR(last.rate_hz, 10.0 - 0.05, 0.01);  // a ramp lags by the time constant
  EXPECT_NEAR(last.position_m.x(), 4.0, 1e-6);
  EXPECT_NEAR(last.position_m.z(), c.flight.altitude_m, 1e-12);
  c.flight.rate_csv.clear();
  EXPECT_THROW(Simulation(c, testing::lab()), std::invalid_argument);  // custom needs a profile
}

}  // namespace
}  // namespace flydar::sim
