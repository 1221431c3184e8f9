// The simulation as a whole: determinism, event order and rates, independence of the random
// streams, clocks, accelerometer physics and laser truth.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/sim/recording.hpp"
#include "test_util.hpp"

namespace flydar::sim {
namespace {

using testing::constant_spin;
using testing::Scratch;

struct OrderSink : Sink {
  std::int64_t last = 0;
  int last_kind = -1;
  bool ordered = true;
  void check(std::int64_t t, int kind) {
    if (t < last || (t == last && kind < last_kind)) ordered = false;
    last = t;
    last_kind = kind;
  }
  void on_truth(const TruthState& s) override { check(s.t_ns, 0); }
  void on_imu(const ImuMeasurement& m) override { check(m.t_ns, 1); }
  void on_laser(const LaserSample& l) override { check(l.t_ns, 2); }
};

TEST(Simulation, EventsInTimeOrderAtTheirRates) {
  SimConfig c = make_scenario("survey");
  c.duration_s = 2.0;
  Simulation sim(c, testing::lab());
  EXPECT_EQ(sim.start_ns(), kDefaultStartNs);
  EXPECT_EQ(sim.end_ns(), kDefaultStartNs + 2'000'000'000);
  OrderSink order;
  // In chunks, as live mode runs it.
  std::size_t total = 0;
  for (std::int64_t t = sim.start_ns(); !sim.done(); t += 7'000'000) total += sim.run_until(t, order);
  EXPECT_TRUE(order.ordered);
  EXPECT_EQ(sim.stats().imu, 400u);       // 200 Hz, first at 5 ms
  EXPECT_EQ(sim.stats().truth, 401u);     // 200 Hz from t = 0 inclusive
  EXPECT_NEAR(static_cast<double>(sim.stats().laser), 32000 * (1 + 50e-6), 1.0);  // 16 kHz, 50 ppm fast
  EXPECT_EQ(total, sim.stats().imu + sim.stats().truth + sim.stats().laser);
  EXPECT_EQ(sim.run_until(sim.end_ns() + 1'000'000'000, order), 0u);
}

TEST(Simulation, DeterministicFromSeed) {
  SimConfig c = make_scenario("hover");
  c.duration_s = 6.0;
  const Recording a = simulate(c, testing::lab());
  const Recording b = simulate(c, testing::lab());
  ASSERT_EQ(a.imu.size(), b.imu.size());
  ASSERT_EQ(a.laser.size(), b.laser.size());
  for (std::size_t i = 0; i < a.imu.size(); ++i) {
    ASSERT_EQ(a.imu[i].gyro_rad_s, b.imu[i].gyro_rad_s);
    ASSERT_EQ(a.imu[i].mag_gauss, b.imu[i].mag_gauss);
    ASSERT_EQ(a.imu[i].time_usec, b.imu[i].time_usec);
  }
  for (std::size_t i = 0; i < a.laser.size(); i += 97) ASSERT_EQ(a.laser[i].range_m, b.laser[i].range_m);
  c.seed = 2;
  const Recording d = simulate(c, testing::lab());
  int differ = 0;
  for (std::size_t i = 0; i < a.imu.size(); ++i) differ += a.imu[i].gyro_rad_s != d.imu[i].gyro_rad_s;
  EXPECT_GT(differ, static_cast<int>(a.imu.size()) / 2);
}

TEST(Simulation, LaserStreamDoesNotDisturbTheImu) {
  SimConfig c = make_scenario("hover");
  c.duration_s = 4.0;
  const Recording with = simulate(c, testing::lab(), true);
  const Recording without = simulate(c, testing::lab(), false);
  ASSERT_EQ(with.imu.size(), without.imu.size());
  EXPECT_TRUE(without.laser.empty());
  for (std::size_t i = 0; i < with.imu.size(); ++i) {
    ASSERT_EQ(with.imu[i].gyro_rad_s, without.imu[i].gyro_rad_s);
    ASSERT_EQ(with.imu[i].mag_gauss, without.imu[i].mag_gauss);
  }
}

TEST(Simulation, DeviceClockHasBootOffsetAndDrift) {
  Scratch s;
  SimConfig c = constant_spin(s, 1.0, 10.0);
  c.imu.clock_drift_ppm = 100.0;
  c.imu.boot_time_s = 42.0;
  const Recording rec = simulate(c, testing::lab(), false);
  for (std::size_t i = 1; i < rec.imu.size(); ++i) ASSERT_GT(rec.imu[i].time_usec, rec.imu[i - 1].time_usec);
  const auto& last = rec.imu.back();
  const double host_s = ns_to_s(last.t_ns - c.start_ns);
  EXPECT_NEAR(static_cast<double>(last.time_usec) * 1e-6, 42.0 + host_s * (1 + 100e-6), 1e-6);
  EXPECT_EQ(last.seq, rec.imu.size() - 1);
}

TEST(Simulation, AccelerometerSeesGravityAndCentripetal) {
  Scratch s;
  SimConfig c = constant_spin(s, 5.0, 1.0);
  c.accel.noise_density_ug_rthz = 0.0;
  c.accel.bias_sigma_m_s2 = 0.0;
  c.imu.offset_m = Eigen::Vector3d(0.04, -0.03, 0.0);
  const Recording rec = simulate(c, testing::lab(), false);
  const double w = 2 * std::numbers::pi * 5.0;
  const auto& m = rec.imu.back();
  // At constant rate about body z: f = -g on z and -w^2 r in the plane (toward the axis).
  const double lsb = c.accel.lsb_g * 9.80665;
  EXPECT_NEAR(m.accel_m_s2.x(), -w * w * 0.04, lsb);
  EXPECT_NEAR(m.accel_m_s2.y(), +w * w * 0.03, lsb);
  EXPECT_NEAR(m.accel_m_s2.z(), -9.80665, lsb);
}

TEST(Simulation, LaserTruthMatchesTheWorld) {
  SimConfig c = make_scenario("survey");
  c.duration_s = 12.0;
  const auto world = testing::lab();
  Simulation sim(c, world);
  Recording rec;
  rec.keep_imu = false;
  sim.run(rec);
  const TruthTrack truth(rec.truth);
  std::size_t returns = 0, floor_hits = 0;
  double err2 = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < rec.laser.size(); i += 13) {
    const LaserSample& l = rec.laser[i];
    ASSERT_EQ(l.index, i);
    // The beam turns with the body: its compass heading equals the body heading (yaw_deg 0)
    // within the tilt's effect.
    EXPECT_LT(std::abs(wrap_pi(l.beam_heading_rad - truth.heading_rad(l.t_ns))), deg_to_rad(1.0));
    if (l.true_range_m <= 0 || l.hit_floor_or_ceiling) continue;
    // Re-cast along the beam's horizontal direction in the world frame (magnetic -> geographic).
    const double alpha_world = l.beam_angle_rad - sim.declination_rad();
    const RayHit h = world->cast(l.origin_m.x(), l.origin_m.y(), std::cos(alpha_world), std::sin(alpha_world), 30.0);
    ASSERT_TRUE(h.hit);
    // Slant range >= horizontal range, by at most 1 / cos(tilt) (tilt < 8 deg).
    EXPECT_GE(l.true_range_m, h.distance_m - 1e-4);
    EXPECT_LE(l.true_range_m, h.distance_m / std::cos(deg_to_rad(8.0)) + 1e-4);
    if (l.quality > 0) {
      ++returns;
      err2 += std::pow(l.range_m - l.true_range_m, 2);
      ++n;
    }
  }
  for (const auto& l : rec.laser) floor_hits += l.hit_floor_or_ceiling;
  EXPECT_GT(returns, 5000u);
  EXPECT_LT(std::sqrt(err2 / n), 0.05);  // noise: 0.5 % of a few metres
  EXPECT_GT(std::sqrt(err2 / n), 0.005);
  // While on the ground at 15 cm the tilted beam can meet the floor; in the air hardly ever.
  EXPECT_LT(floor_hits, rec.laser.size() / 10);
}

}  // namespace
}  // namespace flydar::sim
