// The magnetometer's x/y sinusoid has the true spin frequency, and its phase is the heading
// from magnetic north; PX4-style delivery sets the fresh bits at the magnetometer's own rate.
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

SimConfig ideal_mag(SimConfig c) {
  c.mag.hard_iron_gauss.setZero();
  c.mag.interference_gauss.setZero();
  c.mag.soft_iron = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  c.mag.lsb_gauss = 0.0;
  c.earth.declination_deg = 10.0;  // so that magnetic and geographic north differ
  return c;
}

TEST(Magnetometer, SinusoidHasSpinFrequencyAndPhaseAtMagneticNorth) {
  Scratch s;
  const SimConfig c = ideal_mag(constant_spin(s, 4.9, 3.0));  // not a divisor of 100 Hz: phases sweep
  const Recording rec = simulate(c, testing::lab(), false);
  const TruthTrack truth(rec.truth);
  const double horizontal = c.earth.intensity_gauss * std::cos(deg_to_rad(c.earth.inclination_deg));

  // Phase of the quadrature pair, unwrapped, against the sample instants: a line of slope 2 pi f.
  std::vector<double> t, phase;
  double err2 = 0.0;
  int north_samples = 0;
  for (const auto& m : rec.imu) {
    if (!(m.fields_updated & kUpdatedMag)) continue;
    const double p = std::atan2(-m.mag_gauss.y(), m.mag_gauss.x());
    const double heading = truth.heading_rad(m.mag_sample_ns);
    err2 += std::pow(wrap_pi(p - heading), 2);
    // x = H cos(heading), y = -H sin(heading): at magnetic north x peaks and y crosses zero.
    EXPECT_NEAR(m.mag_gauss.x(), horizontal * std::cos(heading), 0.01);
    EXPECT_NEAR(m.mag_gauss.y(), -horizontal * std::sin(heading), 0.01);
    if (std::abs(wrap_pi(heading)) < deg_to_rad(6.0)) {
      ++north_samples;
      EXPECT_GT(m.mag_gauss.x(), 0.99 * horizontal);
    }
    t.push_back(ns_to_s(m.mag_sample_ns - c.start_ns));
    phase.push_back(phase.empty() ? p : phase.back() + wrap_pi(p - phase.back()));
  }
  ASSERT_GT(t.size(), 250u);
  EXPECT_GT(north_samples, 5);
  EXPECT_LT(std::sqrt(err2 / static_cast<double>(t.size())), 0.01);  // rad: noise 2 mG on 0.40 G

  double st = 0, sp = 0, stt = 0, stp = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sp += phase[i];
    stt += t[i] * t[i];
    stp += t[i] * phase[i];
  }
  const double slope = (n * stp - st * sp) / (n * stt - st * st);
  EXPECT_NEAR(slope / (2 * std::numbers::pi), 4.9, 2e-4);

  // The geographic heading is the magnetic one plus the declination.
  const auto& last = rec.truth.back();
  EXPECT_NEAR(wrap_pi(enu_to_compass(last.yaw_rad) - last.heading_rad), deg_to_rad(10.0), 1e-6);
}

TEST(Magnetometer, FreshBitsAtOwnRateWithLatestValueDelivery) {
  Scratch s;
  SimConfig c = constant_spin(s, 4.0, 2.0);
  c.mag.sample_rate_hz = 100.0;
  c.imu.rate_hz = 200.0;
  Recording rec = simulate(c, testing::lab(), false);
  int fresh = 0;
  std::int64_t prev = 0;
  for (const auto& m : rec.imu) {
    if (!(m.fields_updated & kUpdatedMag)) continue;
    ++fresh;
    EXPECT_LE(m.mag_sample_ns, m.t_ns);
    if (prev) {
      EXPECT_NEAR(static_cast<double>(m.mag_sample_ns - prev), 10e6, 2 * c.mag.jitter_us * 1e3 + 1);
    }
    prev = m.mag_sample_ns;
    EXPECT_EQ(m.mag_samples_lost, 0u);
  }
  EXPECT_NEAR(fresh, 200, 1);

  // A magnetometer faster than the stream: only the newest sample is delivered, the rest are lost.
  c.mag.sample_rate_hz = 150.0;
  c.imu.rate_hz = 100.0;
  c.gyro.raw_rate_hz = 1000.0;
  rec = simulate(c, testing::lab(), false);
  int delivered = 0, lost = 0;
  for (const auto& m : rec.imu) {
    delivered += (m.fields_updated & kUpdatedMag) ? 1 : 0;
    lost += static_cast<int>(m.mag_samples_lost);
  }
  EXPECT_LE(delivered, static_cast<int>(rec.imu.size()));
  EXPECT_NEAR(delivered + lost, 300, 2);
  EXPECT_NEAR(lost, 100, 3);

  // PX4's SENS_MAG_RATE cap: publication at most every 1/15 s (every 7th 10 ms sample).
  c.mag.sample_rate_hz = 100.0;
  c.mag.publish_max_hz = 15.0;
  rec = simulate(c, testing::lab(), false);
  delivered = 0;
  for (const auto& m : rec.imu) delivered += (m.fields_updated & kUpdatedMag) ? 1 : 0;
  EXPECT_GE(delivered, 26);
  EXPECT_LE(delivered, 31);
}

TEST(Magnetometer, DistortionShiftsAndScalesTheCircle) {
  Scratch s;
  SimConfig c = constant_spin(s, 5.0, 2.0);
  c.mag.hard_iron_gauss = Eigen::Vector3d(0.1, -0.2, 0.05);
  c.mag.soft_iron = {1.2, 0, 0, 0, 0.8, 0, 0, 0, 1};
  c.mag.interference_gauss.setZero();
  const Recording rec = simulate(c, testing::lab(), false);
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& m : rec.imu) {
    if (!(m.fields_updated & kUpdatedMag)) continue;
    xmin = std::min(xmin, m.mag_gauss.x());
    xmax = std::max(xmax, m.mag_gauss.x());
    ymin = std::min(ymin, m.mag_gauss.y());
    ymax = std::max(ymax, m.mag_gauss.y());
  }
  const double h = c.earth.intensity_gauss * std::cos(deg_to_rad(c.earth.inclination_deg));
  EXPECT_NEAR((xmin + xmax) / 2, 0.1, 0.01);
  EXPECT_NEAR((ymin + ymax) / 2, -0.2, 0.01);
  EXPECT_NEAR((xmax - xmin) / 2, 1.2 * h, 0.01);
  EXPECT_NEAR((ymax - ymin) / 2, 0.8 * h, 0.01);
}

TEST(Magnetometer, InterferenceFollowsThrottle) {
  Scratch s;
  SimConfig slow = constant_spin(s, 2.0, 2.0), fast = constant_spin(s, 8.0, 2.0);
  for (SimConfig* c : {&slow, &fast}) {
    c->mag.interference_gauss = Eigen::Vector3d(0, 0, 0.1);
    c->mag.hard_iron_gauss.setZero();
  }
  auto mean_z = [](const SimConfig& c) {
    const Recording rec = simulate(c, testing::lab(), false);
    double z = 0;
    int n = 0;
    for (const auto& m : rec.imu) {
      if (m.fields_updated & kUpdatedMag) {
        z += m.mag_gauss.z();
        ++n;
      }
    }
    return z / n;
  };
  // throttle = (rate / 8.2 Hz)^2: 0.059 at 2 Hz, 0.952 at 8 Hz.
  const double t2 = std::pow(2.0 / 8.2, 2), t8 = std::pow(8.0 / 8.2, 2);
  EXPECT_NEAR(mean_z(fast) - mean_z(slow), 0.1 * (t8 - t2), 0.003);
}

}  // namespace
}  // namespace flydar::sim
