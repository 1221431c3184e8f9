#include "scenarios.hpp"

#include <cmath>
#include <stdexcept>

#include "flydar/common/frames.hpp"
#include "flydar/common/time.hpp"
#include "flydar/imu_gateway/parser.hpp"
#include "flydar/imu_gateway/sample_builder.hpp"
#include "flydar/rate_estimator/io/imu_file.hpp"
#include "synthetic.hpp"

#if FLYDAR_HAVE_SIM
#include "flydar/sim/mavlink.hpp"
#include "flydar/sim/recording.hpp"
#include "flydar/sim/world.hpp"
#endif

namespace flydar::rate::bench {

bool have_simulator() { return FLYDAR_HAVE_SIM != 0; }

namespace {

Scenario synthetic(const std::string& name, const ScenarioOptions& o) {
  testing::SyntheticConfig c;
  // As the simulator's defaults: 200 Hz IMU, 100 Hz magnetometer 0.5 ms late with 0.1 ms jitter,
  // 2 mG noise on a 0.399 G horizontal field, gyro 0.0025 rad/s, IMU 3.2 cm off the axis.
  c.imu_hz = 200;
  c.mag_hz = 100;
  c.mag_clock_ppm = 0;
  c.mag_latency_s = 5e-4;
  c.mag_jitter_s = 1e-4;
  c.mag_noise_g = 0.002;
  c.field_h_g = 0.399;
  c.field_v_g = -0.122;
  c.hard_x_g = 0.08;
  c.hard_y_g = -0.05;
  c.soft_xx = 1.04;
  c.soft_xy = 0.02;
  c.soft_yy = 0.97;
  c.gyro_noise_rad_s = 0.0025;
  c.seed = static_cast<std::uint32_t>(o.seed);
  if (name == "rig") {
    c.tau_s = 0.4;
    c.tilt_rad = deg_to_rad(0.2);
    c.command = {{0.0, 0.0}};
    for (int i = 0; i < 15; ++i) c.command.push_back({2.0 + 8.0 * i, 3.0 + i * (8.0 / 14.0)});
    c.command.push_back({122.0, 0.0});
    c.initial_rate_hz = 0;
    c.duration_s = 126;
  } else if (name == "hover" || name == "survey") {
    c.tau_s = 0.6;
    c.tilt_rad = deg_to_rad(1.5);
    c.command = {{0.0, 0.0}, {1.0, 5.8}};
    c.command_noise_hz = 0.08;
    c.initial_rate_hz = 0;
    c.duration_s = name == "hover" ? 55 : 90;
  } else {
    throw std::invalid_argument("unknown scenario " + name);
  }
  if (o.mag_hz > 0) c.mag_hz = o.mag_hz;
  c.mag_noise_g *= o.noise_scale;
  const auto run = testing::generate(c);
  Scenario s;
  s.name = name;
  s.source = "synthetic";
  s.samples = run.samples;
  std::vector<double> t, r, h, cmd;
  for (std::size_t i = 0; i < run.truth.t_s.size(); i += 10) {
    t.push_back(run.truth.t_s[i]);
    r.push_back(rad_s_to_hz(run.truth.rate_rad_s[i]));
    h.push_back(run.truth.heading_rad[i]);
    double k = c.command.front().rate_hz;
    for (const auto& st : c.command)
      if (t.back() >= st.t_s) k = st.rate_hz;
    cmd.push_back(k);
  }
  s.truth = eval::TruthSeries(t, r, h, cmd);
  s.mag_amplitude_g = c.field_h_g;
  s.mag_noise_g = c.mag_noise_g;
  s.mag_hz = c.mag_hz;
  s.gyro_limit_hz = rad_s_to_hz(c.gyro_range_rad_s);
  return s;
}

#if FLYDAR_HAVE_SIM
Scenario simulated(const std::string& name, const ScenarioOptions& o) {
  sim::SimConfig cfg = sim::make_scenario(name);
  cfg.seed = o.seed;
  if (o.mag_hz > 0) cfg.mag.sample_rate_hz = o.mag_hz;
  cfg.mag.noise_gauss *= o.noise_scale;
  if (o.no_tilt) cfg.flight.tilt_rms_deg = cfg.rig.tilt_rms_deg = 0.0;
  if (o.no_motor_field) cfg.mag.interference_gauss.setZero();
  if (o.no_rate_noise) cfg.flight.rate_noise_rms_hz = 0.0;
  const auto world = sim::World::load(cfg.world);
  const sim::Recording rec = sim::simulate(cfg, world, /*laser=*/false);

  // Through the wire format and the gateway, exactly as live (transport latency o.transport_s: the
  // clock mapper maps the device clock onto the least-delayed arrivals, so it stays in the stamps).
  sim::mavlink::Framer framer(2, 1, 1);
  mavlink::Parser parser;
  imu::SampleBuilderConfig gateway;
  gateway.clock.min_latency_s = o.link_latency_s;
  imu::SampleBuilder builder(gateway);
  Scenario s;
  s.name = name;
  s.source = "simulator";
  for (const auto& m : rec.imu) {
    const auto bytes = framer.frame(sim::mavlink::kHighresImu, sim::mavlink::pack_highres_imu(m));
    parser.feed(bytes, [&](const mavlink::Frame& f) {
      auto r = builder.add(f, m.t_ns + s_to_ns(o.transport_s));
      if (r.sample) s.samples.push_back(io::to_input(*r.sample));
    });
  }
  std::vector<double> t, r, h, cmd;
  for (const auto& tr : rec.truth) {
    t.push_back(ns_to_s(tr.t_ns));
    r.push_back(tr.rate_hz);
    h.push_back(tr.heading_rad);
    cmd.push_back(tr.rate_command_hz);
  }
  s.truth = eval::TruthSeries(t, r, h, cmd);
  s.mag_amplitude_g = cfg.earth.intensity_gauss * std::cos(deg_to_rad(cfg.earth.inclination_deg));
  s.mag_noise_g = cfg.mag.noise_gauss;
  s.mag_hz = cfg.mag.sample_rate_hz;
  s.gyro_limit_hz = cfg.gyro.range_dps / 360.0;
  s.gyro_sample_hz = cfg.gyro.raw_rate_hz;
  return s;
}
#endif

}  // namespace

Scenario make_scenario(const std::string& name, const ScenarioOptions& o) {
#if FLYDAR_HAVE_SIM
  if (!o.synthetic) return simulated(name, o);
#endif
  return synthetic(name, o);
}

}  // namespace flydar::rate::bench
