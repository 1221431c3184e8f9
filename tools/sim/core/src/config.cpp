#include "flydar/sim/config.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace flydar::sim {
namespace {

void get_vec3(ConfigMap& m, const std::string& key, Eigen::Vector3d& v) {
  if (!m.has(key)) {
    m.get(key, v.x());  // marks the key as known
    return;
  }
  std::vector<double> list;
  m.get(key, list);
  if (list.size() != 3) m.fail(key, "must be a list of three numbers [x, y, z]");
  v = Eigen::Vector3d(list[0], list[1], list[2]);
}

// Resolves a path given in a YAML file against that file's folder.
void get_path(ConfigMap& m, const std::string& key, std::string& out) {
  std::string value;
  m.get(key, value);
  if (value.empty()) return;
  std::filesystem::path p(value);
  if (p.is_relative() && !m.file().empty() && m.file() != "<string>") {
    p = std::filesystem::path(m.file()).parent_path() / p;
  }
  out = p.lexically_normal().string();
}

constexpr double kBig = 1e9;

void load_flight(ConfigMap m, FlightConfig& f) {
  m.get("rate_time_constant_s", f.rate_time_constant_s, 0.001, 100.0);
  m.get("hover_rate_hz", f.hover_rate_hz, 0.0, 100.0);
  m.get("climb_rate_delta_hz", f.climb_rate_delta_hz, -100.0, 100.0);
  m.get("rate_noise_rms_hz", f.rate_noise_rms_hz, 0.0, 10.0);
  m.get("rate_noise_time_s", f.rate_noise_time_s, 0.01, 1000.0);
  m.get("full_throttle_rate_hz", f.full_throttle_rate_hz, 0.1, 100.0);
  m.get("idle_s", f.idle_s, 0.0, kBig);
  m.get("spinup_s", f.spinup_s, 0.0, kBig);
  m.get("climb_s", f.climb_s, 0.01, kBig);
  m.get("altitude_m", f.altitude_m, 0.0, 100.0);
  m.get("ground_height_m", f.ground_height_m, 0.0, 10.0);
  m.get("hover_s", f.hover_s, 0.0, kBig);
  m.get("descent_s", f.descent_s, 0.01, kBig);
  m.get("spindown_s", f.spindown_s, 0.0, kBig);
  m.get("drift_rms_m", f.drift_rms_m, 0.0, 10.0);
  m.get("drift_time_s", f.drift_time_s, 0.01, 1000.0);
  m.get("tilt_rms_deg", f.tilt_rms_deg, 0.0, 20.0);
  m.get("tilt_time_s", f.tilt_time_s, 0.01, 1000.0);
  m.get("max_speed_m_s", f.max_speed_m_s, 0.0, 100.0);
  m.get("path_clearance_m", f.path_clearance_m, 0.0, 100.0);
  m.get("start_x_m", f.start_x_m);
  m.get("start_y_m", f.start_y_m);
  m.get("initial_heading_deg", f.initial_heading_deg);
  get_path(m, "rate_csv", f.rate_csv);
  get_path(m, "path_csv", f.path_csv);
}

void load_rig(ConfigMap m, RigConfig& r) {
  m.get("first_hz", r.first_hz, -100.0, 100.0);
  m.get("last_hz", r.last_hz, -100.0, 100.0);
  m.get("steps", r.steps, 1, 1000);
  m.get("step_s", r.step_s, 0.01, kBig);
  m.get("settle_s", r.settle_s, 0.0, kBig);
  m.get("spindown_s", r.spindown_s, 0.0, kBig);
  m.get("time_constant_s", r.time_constant_s, 0.001, 100.0);
  m.get("tilt_rms_deg", r.tilt_rms_deg, 0.0, 20.0);
  m.get("height_m", r.height_m, 0.0, 100.0);
}

void load_earth(ConfigMap m, EarthFieldConfig& e) {
  m.get("location", e.location);
  m.get("declination_deg", e.declination_deg, -180.0, 180.0);
  m.get("inclination_deg", e.inclination_deg, -90.0, 90.0);
  m.get("intensity_gauss", e.intensity_gauss, 0.0, 10.0);
}

void load_imu(ConfigMap m, ImuConfig& i) {
  m.get("rate_hz", i.rate_hz, 1.0, 10000.0);
  m.get("clock_drift_ppm", i.clock_drift_ppm, -10000.0, 10000.0);
  m.get("boot_time_s", i.boot_time_s, 0.0, 1e7);
  get_vec3(m, "offset_m", i.offset_m);
  m.get("temperature_c", i.temperature_c, -100.0, 200.0);
  m.get("baro_rate_hz", i.baro_rate_hz, 0.0, 1000.0);
  m.get("baro_noise_hpa", i.baro_noise_hpa, 0.0, 100.0);
}

void load_gyro(ConfigMap m, GyroConfig& g) {
  m.get("range_dps", g.range_dps, 1.0, 100000.0);
  m.get_enum("over_range", g.over_range, {{"clip", GyroOverRange::Clip}, {"invert", GyroOverRange::Invert}});
  m.get("lsb_dps", g.lsb_dps, 1e-9, 100.0);
  m.get("noise_density_dps_rthz", g.noise_density_dps_rthz, 0.0, 100.0);
  m.get("bias_sigma_dps", g.bias_sigma_dps, 0.0, 1000.0);
  m.get("bias_walk_dps_rts", g.bias_walk_dps_rts, 0.0, 100.0);
  m.get("raw_rate_hz", g.raw_rate_hz, 1.0, 100000.0);
}

void load_accel(ConfigMap m, AccelConfig& a) {
  m.get("range_g", a.range_g, 0.1, 1000.0);
  m.get("lsb_g", a.lsb_g, 1e-9, 10.0);
  m.get("noise_density_ug_rthz", a.noise_density_ug_rthz, 0.0, 1e6);
  m.get("bias_sigma_m_s2", a.bias_sigma_m_s2, 0.0, 100.0);
}

void load_mag(ConfigMap m, MagConfig& g) {
  m.get("sample_rate_hz", g.sample_rate_hz, 1.0, 10000.0);
  m.get("publish_max_hz", g.publish_max_hz, 0.0, 10000.0);
  m.get("jitter_us", g.jitter_us, 0.0, 1e6);
  m.get("latency_us", g.latency_us, 0.0, 1e6);
  m.get("noise_gauss", g.noise_gauss, 0.0, 10.0);
  m.get("lsb_gauss", g.lsb_gauss, 0.0, 10.0);
  get_vec3(m, "hard_iron_gauss", g.hard_iron_gauss);
  m.get("soft_iron", g.soft_iron);
  if (g.soft_iron.size() != 9) m.fail("soft_iron", "must be a list of nine numbers (row-major 3x3)");
  get_vec3(m, "interference_gauss", g.interference_gauss);
}

void load_laser(ConfigMap m, LaserConfig& l) {
  m.get("enabled", l.enabled);
  m.get("rate_hz", l.rate_hz, 1.0, 1e6);
  m.get("clock_drift_ppm", l.clock_drift_ppm, -10000.0, 10000.0);
  get_vec3(m, "offset_m", l.offset_m);
  m.get("yaw_deg", l.yaw_deg, -360.0, 360.0);
  m.get("range_min_m", l.range_min_m, 0.0, 1000.0);
  m.get("range_max_m", l.range_max_m, 0.01, 1000.0);
  m.get("noise_fraction", l.noise_fraction, 0.0, 1.0);
  m.get("noise_min_m", l.noise_min_m, 0.0, 10.0);
  m.get("dropout_probability", l.dropout_probability, 0.0, 1.0);
  m.get("grazing_deg", l.grazing_deg, 0.0, 90.0);
  m.get("grazing_dropout_probability", l.grazing_dropout_probability, 0.0, 1.0);
  m.get("far_fraction", l.far_fraction, 0.0, 1.0);
  m.get("far_dropout_probability", l.far_dropout_probability, 0.0, 1.0);
  m.get("ceiling_m", l.ceiling_m, 0.0, 1000.0);
  m.get_enum("angle_field", l.angle_field, {{"fixed", LaserAngleField::Fixed}, {"heading", LaserAngleField::Heading}});
}

}  // namespace

std::string_view scenario_name(Scenario s) {
  switch (s) {
    case Scenario::Rig: return "rig";
    case Scenario::Hover: return "hover";
    case Scenario::Survey: return "survey";
    case Scenario::Custom: return "custom";
  }
  return "?";
}

bool parse_scenario(std::string_view name, Scenario& out) {
  for (Scenario s : {Scenario::Rig, Scenario::Hover, Scenario::Survey, Scenario::Custom}) {
    if (scenario_name(s) == name) {
      out = s;
      return true;
    }
  }
  return false;
}

SimConfig make_scenario(std::string_view name) {
  SimConfig c;
  if (!parse_scenario(name, c.scenario)) {
    throw std::invalid_argument("unknown scenario '" + std::string(name) + "' (rig, hover, survey, custom)");
  }
  if (c.scenario == Scenario::Rig) {
    c.flight.rate_time_constant_s = c.rig.time_constant_s;
    c.flight.tilt_rms_deg = c.rig.tilt_rms_deg;
    c.flight.rate_noise_rms_hz = 0.0;
    c.flight.drift_rms_m = 0.0;
  }
  return c;
}

void load_sim_config(ConfigMap& m, SimConfig& c) {
  std::string scenario;
  m.get("scenario", scenario);
  if (!scenario.empty() && !parse_scenario(scenario, c.scenario)) {
    m.fail("scenario", "must be one of {rig, hover, survey, custom}, got '" + scenario + "'");
  }
  std::string world;
  m.get("world", world);
  if (!world.empty()) {
    const bool bare = world.find('/') == std::string::npos && std::filesystem::path(world).extension() != ".yaml";
    if (bare) {
      c.world = world;
    } else {
      ConfigMap copy = m;
      get_path(copy, "world", c.world);
    }
  }
  m.get("seed", c.seed);
  m.get("duration_s", c.duration_s, 0.0, 1e7);
  m.get("start_ns", c.start_ns);
  m.get("truth_rate_hz", c.truth_rate_hz, 0.0, 100000.0);
  load_flight(m.section("flight"), c.flight);
  load_rig(m.section("rig"), c.rig);
  load_earth(m.section("earth"), c.earth);
  load_imu(m.section("imu"), c.imu);
  load_gyro(m.section("gyro"), c.gyro);
  load_accel(m.section("accel"), c.accel);
  load_mag(m.section("mag"), c.mag);
  load_laser(m.section("laser"), c.laser);
}

SimConfig load_sim_config_file(const std::string& yaml_path, std::string_view scenario_override) {
  ConfigMap m = ConfigMap::load_file(yaml_path);
  std::string scenario(scenario_override);
  if (scenario.empty()) m.get("scenario", scenario);
  if (scenario.empty()) scenario = "survey";
  Scenario s;
  if (!parse_scenario(scenario, s)) {
    if (scenario_override.empty()) m.fail("scenario", "must be one of {rig, hover, survey, custom}, got '" + scenario + "'");
    throw std::invalid_argument("unknown scenario '" + scenario + "' (rig, hover, survey, custom)");
  }
  SimConfig c = make_scenario(scenario);
  load_sim_config(m, c);
  if (!scenario_override.empty()) c.scenario = s;
  m.finish();
  return c;
}

void validate(const SimConfig& c) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(c.imu.rate_hz > 0, "imu.rate_hz must be positive");
  need(c.gyro.raw_rate_hz >= c.imu.rate_hz, "gyro.raw_rate_hz must be at least imu.rate_hz");
  need(c.mag.sample_rate_hz > 0, "mag.sample_rate_hz must be positive");
  need(c.mag.jitter_us * 2e-6 < 1.0 / c.mag.sample_rate_hz, "mag.jitter_us must be smaller than half the sample period");
  need(c.mag.soft_iron.size() == 9, "mag.soft_iron must have nine entries");
  need(c.laser.range_min_m < c.laser.range_max_m, "laser.range_min_m must be below laser.range_max_m");
  need(c.laser.rate_hz > 0, "laser.rate_hz must be positive");
  need(c.rig.steps >= 1, "rig.steps must be at least 1");
  need(c.flight.ground_height_m > c.laser.offset_m.z() || c.laser.offset_m.z() <= 0,
       "flight.ground_height_m must keep the laser (laser.offset_m z, below the hub) above the floor");
  need(c.truth_rate_hz >= 0, "truth_rate_hz must not be negative");
  need(c.duration_s >= 0, "duration_s must not be negative");
}

}  // namespace flydar::sim
