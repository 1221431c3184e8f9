#include "flydar/sim/config.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace flydar::sim {
namespace {

constexpr double kBig = 1e9;

// Every configuration key is listed once, in visit_*(): the loader reads it from YAML with its
// range, the dumper prints it with its default and source.

// Reads keys from a ConfigMap.
struct Loader {
  ConfigMap m;
  template <typename T>
  void num(const char* key, T& v, T lo, T hi, const char*) {
    m.get(key, v, lo, hi);
  }
  void any(const char* key, double& v, const char*) { m.get(key, v); }
  void flag(const char* key, bool& v, const char*) { m.get(key, v); }
  void text(const char* key, std::string& v, const char*) { m.get(key, v); }
  void path(const char* key, std::string& v, const char*) {
    std::string value;
    m.get(key, value);
    if (value.empty()) return;
    std::filesystem::path p(value);
    if (p.is_relative() && !m.file().empty() && m.file() != "<string>") p = std::filesystem::path(m.file()).parent_path() / p;
    v = p.lexically_normal().string();
  }
  void vec3(const char* key, Eigen::Vector3d& v, const char*) {
    if (!m.has(key)) {
      m.get(key, v.x());  // marks the key as known
      return;
    }
    std::vector<double> list;
    m.get(key, list);
    if (list.size() != 3) m.fail(key, "must be a list of three numbers [x, y, z]");
    v = Eigen::Vector3d(list[0], list[1], list[2]);
  }
  void list(const char* key, std::vector<double>& v, std::size_t n, const char*) {
    m.get(key, v);
    if (v.size() != n) m.fail(key, "must be a list of " + std::to_string(n) + " numbers");
  }
  template <typename E>
  void choice(const char* key, E& v, const std::vector<std::pair<std::string, E>>& choices, const char*) {
    m.get_enum(key, v, choices);
  }
  Loader section(const char* key, const char*) { return Loader{m.section(key)}; }
  void end() {}
};

std::string number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";  // keep it a float in YAML
  if (s == "nan" || s == "-nan") return ".nan";
  return s;
}

// Prints keys as commented YAML.
struct Dumper {
  std::ostringstream* out;
  std::string indent;
  void line(const char* key, const std::string& value, const char* doc) {
    *out << indent << key << ": " << value;
    if (doc && *doc) *out << "  # " << doc;
    *out << "\n";
  }
  template <typename T>
  void num(const char* key, T& v, T, T, const char* doc) {
    if constexpr (std::is_floating_point_v<T>) {
      line(key, number(v), doc);
    } else {
      line(key, std::to_string(v), doc);
    }
  }
  void any(const char* key, double& v, const char* doc) { line(key, number(v), doc); }
  void flag(const char* key, bool& v, const char* doc) { line(key, v ? "true" : "false", doc); }
  void text(const char* key, std::string& v, const char* doc) { line(key, "\"" + v + "\"", doc); }
  void path(const char* key, std::string& v, const char* doc) { line(key, "\"" + v + "\"", doc); }
  void vec3(const char* key, Eigen::Vector3d& v, const char* doc) {
    line(key, "[" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + "]", doc);
  }
  void list(const char* key, std::vector<double>& v, std::size_t, const char* doc) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
    line(key, s + "]", doc);
  }
  template <typename E>
  void choice(const char* key, E& v, const std::vector<std::pair<std::string, E>>& choices, const char* doc) {
    for (const auto& [name, value] : choices) {
      if (value == v) line(key, name, doc);
    }
  }
  Dumper section(const char* key, const char* doc) {
    *out << "\n" << indent << key << ":";
    if (doc && *doc) *out << "  # " << doc;
    *out << "\n";
    return Dumper{out, indent + "  "};
  }
  void end() {}
};

template <typename V>
void visit_flight(V& v, FlightConfig& f) {
  v.num("rate_time_constant_s", f.rate_time_constant_s, 0.001, 100.0, "first-order rate response (assumed for a 1 m, 0.5 kg airframe)");
  v.num("hover_rate_hz", f.hover_rate_hz, 0.0, 100.0, "paper III-C: fd ~ 5.8 Hz");
  v.num("climb_rate_delta_hz", f.climb_rate_delta_hz, -100.0, 100.0, "extra rate climbing, less descending (assumed)");
  v.num("rate_noise_rms_hz", f.rate_noise_rms_hz, 0.0, 10.0, "pilot-like throttle noise on the command, rms (assumed)");
  v.num("rate_noise_time_s", f.rate_noise_time_s, 0.01, 1000.0, "its time scale (assumed)");
  v.num("full_throttle_rate_hz", f.full_throttle_rate_hz, 0.1, 100.0, "throttle = (rate / this)^2, hover ~ 0.5 (assumed)");
  v.num("idle_s", f.idle_s, 0.0, kBig, "on the ground, motor off, before spin-up");
  v.num("spinup_s", f.spinup_s, 0.0, kBig, "spin-up on the ground before lift-off");
  v.num("climb_s", f.climb_s, 0.01, kBig, "take-off climb");
  v.num("altitude_m", f.altitude_m, 0.0, 100.0, "hover / survey hub height");
  v.num("ground_height_m", f.ground_height_m, 0.0, 10.0, "hub height when landed (assumed)");
  v.num("hover_s", f.hover_s, 0.0, kBig, "hover scenario: time at altitude");
  v.num("descent_s", f.descent_s, 0.01, kBig, "descent");
  v.num("spindown_s", f.spindown_s, 0.0, kBig, "on the ground after landing, motor off");
  v.num("drift_rms_m", f.drift_rms_m, 0.0, 10.0, "hover position wander per axis, rms (assumed)");
  v.num("drift_time_s", f.drift_time_s, 0.01, 1000.0, "its time scale (assumed)");
  v.num("tilt_rms_deg", f.tilt_rms_deg, 0.0, 20.0, "spin-axis wobble per axis, rms (assumed)");
  v.num("tilt_time_s", f.tilt_time_s, 0.01, 1000.0, "its time scale (assumed)");
  v.num("max_speed_m_s", f.max_speed_m_s, 0.0, 100.0, "faster paths are rejected (issue 3: <= 0.5 m/s)");
  v.num("path_clearance_m", f.path_clearance_m, 0.0, 100.0, "flown positions keep this from walls (paper: 1 m wingspan, + 0.1 m)");
  v.any("start_x_m", f.start_x_m, "take-off point; .nan = the path's first point, else the world's centre");
  v.any("start_y_m", f.start_y_m, "");
  v.any("initial_heading_deg", f.initial_heading_deg, "magnetic heading at t = 0; .nan = drawn from the seed");
  v.path("rate_csv", f.rate_csv, "custom rate command (t_s, rate_hz), absolute time");
  v.path("path_csv", f.path_csv, "path (t_s, x_m, y_m); survey: t = 0 at the end of the climb; default <world>_path.csv");
}

template <typename V>
void visit_rig(V& v, RigConfig& r) {
  v.num("first_hz", r.first_hz, -100.0, 100.0, "issue 3: ~3 Hz ..");
  v.num("last_hz", r.last_hz, -100.0, 100.0, ".. ~11 Hz, twice the 5.56 Hz gyro limit");
  v.num("steps", r.steps, 1, 1000, "paper III-B: PWM 1170-1310 us at 10 us = 15 steps");
  v.num("step_s", r.step_s, 0.01, kBig, "hold per step, 'several seconds' (assumed)");
  v.num("settle_s", r.settle_s, 0.0, kBig, "still before the first step");
  v.num("spindown_s", r.spindown_s, 0.0, kBig, "command 0 after the last step");
  v.num("time_constant_s", r.time_constant_s, 0.001, 100.0, "rig rate response (assumed: high-torque BLDC)");
  v.num("tilt_rms_deg", r.tilt_rms_deg, 0.0, 20.0, "rig wobble (assumed)");
  v.num("height_m", r.height_m, 0.0, 100.0, "rig hub height (assumed)");
}

template <typename V>
void visit_earth(V& v, EarthFieldConfig& e) {
  v.text("location", e.location, "the paper's lab");
  v.num("declination_deg", e.declination_deg, -180.0, 180.0, "east of geographic north (approx. WMM2020 there)");
  v.num("inclination_deg", e.inclination_deg, -90.0, 90.0, "positive down (approx. WMM2020: the field points up there)");
  v.num("intensity_gauss", e.intensity_gauss, 0.0, 10.0, "total intensity (approx. WMM2020)");
}

template <typename V>
void visit_imu(V& v, ImuConfig& i) {
  v.num("rate_hz", i.rate_hz, 1.0, 10000.0, "HIGHRES_IMU stream (mavlink stream -s HIGHRES_IMU -r 200; PX4 onboard default 50)");
  v.num("clock_drift_ppm", i.clock_drift_ppm, -10000.0, 10000.0, "autopilot crystal vs host (assumed)");
  v.num("boot_time_s", i.boot_time_s, 0.0, 1e7, "autopilot uptime at t = 0 (time_usec offset)");
  v.vec3("offset_m", i.offset_m, "IMU from the spin axis, body FRD (assumed)");
  v.num("temperature_c", i.temperature_c, -100.0, 200.0, "board temperature (assumed)");
  v.num("baro_rate_hz", i.baro_rate_hz, 0.0, 1000.0, "pressure fields update rate (assumed)");
  v.num("baro_noise_hpa", i.baro_noise_hpa, 0.0, 100.0, "MS5611 datasheet, RMS at OSR 4096");
}

template <typename V>
void visit_gyro(V& v, GyroConfig& g) {
  v.num("range_dps", g.range_dps, 1.0, 100000.0, "MPU-9250 / ICM-20608 FS_SEL 3, as PX4 sets");
  v.choice("over_range", g.over_range, {{"clip", GyroOverRange::Clip}, {"invert", GyroOverRange::Invert}},
           "clip | invert (16-bit wrap, ICM-206xx-like)");
  v.num("lsb_dps", g.lsb_dps, 1e-9, 100.0, "1 / 16.4 LSB/(deg/s) (MPU-9250 datasheet)");
  v.num("noise_density_dps_rthz", g.noise_density_dps_rthz, 0.0, 100.0, "MPU-9250 datasheet");
  v.num("bias_sigma_dps", g.bias_sigma_dps, 0.0, 1000.0, "residual after PX4 calibration (assumed)");
  v.num("bias_walk_dps_rts", g.bias_walk_dps_rts, 0.0, 100.0, "bias random walk (assumed)");
  v.num("raw_rate_hz", g.raw_rate_hz, 1.0, 100000.0, "raw samples averaged per IMU sample (PX4 1 kHz gyro)");
}

template <typename V>
void visit_accel(V& v, AccelConfig& a) {
  v.num("range_g", a.range_g, 0.1, 1000.0, "PX4 sets +-16 g");
  v.num("lsb_g", a.lsb_g, 1e-9, 10.0, "1 / 2048 LSB/g (MPU-9250 datasheet)");
  v.num("noise_density_ug_rthz", a.noise_density_ug_rthz, 0.0, 1e6, "MPU-9250 datasheet");
  v.num("bias_sigma_m_s2", a.bias_sigma_m_s2, 0.0, 100.0, "residual after calibration (assumed)");
}

template <typename V>
void visit_mag(V& v, MagConfig& g) {
  v.num("sample_rate_hz", g.sample_rate_hz, 1.0, 10000.0, "50..150: AK8963 mode 2 = 100 Hz; PX4 HMC5883 driver 150 Hz");
  v.num("publish_max_hz", g.publish_max_hz, 0.0, 10000.0, "PX4 SENS_MAG_RATE cap; 0 = none (PX4 default 15)");
  v.num("jitter_us", g.jitter_us, 0.0, 1e6, "sample instant jitter, uniform +- (assumed)");
  v.num("latency_us", g.latency_us, 0.0, 1e6, "measurement -> available (assumed)");
  v.num("noise_gauss", g.noise_gauss, 0.0, 10.0, "HMC5883L / HMC5983 datasheet noise floor, 2 mG");
  v.num("lsb_gauss", g.lsb_gauss, 0.0, 10.0, "1 / 1090 LSB/Ga at +-1.3 Ga (HMC5883L)");
  v.vec3("hard_iron_gauss", g.hard_iron_gauss, "assumed, typical PX4 calibration offsets");
  v.list("soft_iron", g.soft_iron, 9, "row-major 3x3 (assumed)");
  v.vec3("interference_gauss", g.interference_gauss, "motor-current field at full throttle, body FRD (assumed)");
}

template <typename V>
void visit_laser(V& v, LaserConfig& l) {
  v.flag("enabled", l.enabled, "");
  v.num("rate_hz", l.rate_hz, 1.0, 1e6, "paper III-A: RPLIDAR-A3 module, up to 16,000 samples/s");
  v.num("clock_drift_ppm", l.clock_drift_ppm, -10000.0, 10000.0, "sample clock vs host (assumed)");
  v.vec3("offset_m", l.offset_m, "beam origin from the spin axis, body FRD (assumed)");
  v.num("yaw_deg", l.yaw_deg, -360.0, 360.0, "beam from body +x about body z (issue 3: along x)");
  v.num("range_min_m", l.range_min_m, 0.0, 1000.0, "RPLIDAR A3 datasheet");
  v.num("range_max_m", l.range_max_m, 0.01, 1000.0, "RPLIDAR A3 datasheet (white target)");
  v.num("noise_fraction", l.noise_fraction, 0.0, 1.0, "sigma / range (A3 accuracy 1% <= 3 m taken as 2 sigma)");
  v.num("noise_min_m", l.noise_min_m, 0.0, 10.0, "sigma floor (assumed)");
  v.num("dropout_probability", l.dropout_probability, 0.0, 1.0, "random no-returns (assumed)");
  v.num("grazing_deg", l.grazing_deg, 0.0, 90.0, "incidence beyond this ...");
  v.num("grazing_dropout_probability", l.grazing_dropout_probability, 0.0, 1.0, "... loses the return this often (assumed)");
  v.num("far_fraction", l.far_fraction, 0.0, 1.0, "beyond far_fraction * range_max_m dropouts rise ...");
  v.num("far_dropout_probability", l.far_dropout_probability, 0.0, 1.0, "... to this at range_max_m (assumed)");
  v.num("ceiling_m", l.ceiling_m, 0.0, 1000.0, "ceiling height the tilted beam may hit; 0 = none");
  v.choice("angle_field", l.angle_field, {{"fixed", LaserAngleField::Fixed}, {"heading", LaserAngleField::Heading}},
           "RPLIDAR angle field: fixed (0) | heading (true beam heading, for debugging)");
}

template <typename V>
void visit(V& v, SimConfig& c) {
  v.choice("scenario", c.scenario,
           {{"rig", Scenario::Rig}, {"hover", Scenario::Hover}, {"survey", Scenario::Survey}, {"custom", Scenario::Custom}},
           "rig | hover | survey | custom");
  v.text("world", c.world, "lab | office | a map_server YAML path");
  v.num("seed", c.seed, std::uint64_t{0}, ~std::uint64_t{0}, "noise and random draws");
  v.num("duration_s", c.duration_s, 0.0, 1e7, "0 = the scenario's length");
  v.num("start_ns", c.start_ns, std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max(),
        "host-clock instant of t = 0 (default 2024-01-01T00:00:00Z)");
  v.num("truth_rate_hz", c.truth_rate_hz, 0.0, 100000.0, "0 = the IMU rate");
  auto visit_section = [&](const char* key, const char* doc, auto&& fn) {
    auto sub = v.section(key, doc);
    fn(sub);
    sub.end();
  };
  visit_section("flight", "spin and flight", [&](auto& s) { visit_flight(s, c.flight); });
  visit_section("rig", "the rotating-rig staircase", [&](auto& s) { visit_rig(s, c.rig); });
  visit_section("earth", "the Earth's field", [&](auto& s) { visit_earth(s, c.earth); });
  visit_section("imu", "PX4 IMU stream and clock", [&](auto& s) { visit_imu(s, c.imu); });
  visit_section("gyro", "", [&](auto& s) { visit_gyro(s, c.gyro); });
  visit_section("accel", "", [&](auto& s) { visit_accel(s, c.accel); });
  visit_section("mag", "magnetometer and PX4 delivery", [&](auto& s) { visit_mag(s, c.mag); });
  visit_section("laser", "", [&](auto& s) { visit_laser(s, c.laser); });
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

void load_sim_config(ConfigMap& yaml, SimConfig& config) {
  const std::string world_before = config.world;
  Loader loader{yaml};
  visit(loader, config);
  // A world given as a file is relative to the YAML file; a bare name is a built-in world.
  if (config.world != world_before) {
    const std::filesystem::path p(config.world);
    const bool bare = config.world.find('/') == std::string::npos && p.extension() != ".yaml" && p.extension() != ".yml";
    if (!bare && p.is_relative() && !yaml.file().empty() && yaml.file() != "<string>") {
      config.world = (std::filesystem::path(yaml.file()).parent_path() / p).lexically_normal().string();
    }
  }
}

SimConfig load_sim_config_file(const std::string& yaml_path, std::string_view scenario_override) {
  ConfigMap m = ConfigMap::load_file(yaml_path);
  SimConfig c = scenario_preset(m, scenario_override);
  load_sim_config(m, c);
  if (!scenario_override.empty()) parse_scenario(scenario_override, c.scenario);
  m.finish();
  return c;
}

SimConfig scenario_preset(ConfigMap& yaml, std::string_view scenario_override) {
  std::string scenario(scenario_override);
  if (scenario.empty()) yaml.get("scenario", scenario);
  if (scenario.empty()) scenario = scenario_name(SimConfig{}.scenario);
  Scenario s;
  if (!parse_scenario(scenario, s)) {
    if (scenario_override.empty()) yaml.fail("scenario", "must be one of {rig, hover, survey, custom}, got '" + scenario + "'");
    throw std::invalid_argument("unknown scenario '" + scenario + "' (rig, hover, survey, custom)");
  }
  return make_scenario(scenario);
}

std::string dump_sim_config(const SimConfig& config) {
  SimConfig copy = config;
  std::ostringstream out;
  out << "# flydar-sim configuration (every key, with its value and source)\n";
  Dumper d{&out, ""};
  visit(d, copy);
  return out.str();
}

void validate(const SimConfig& c) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(c.gyro.raw_rate_hz >= c.imu.rate_hz, "gyro.raw_rate_hz must be at least imu.rate_hz");
  need(c.mag.jitter_us * 2e-6 < 1.0 / c.mag.sample_rate_hz, "mag.jitter_us must be below half the sample period");
  need(c.mag.soft_iron.size() == 9, "mag.soft_iron must have nine entries");
  need(c.laser.range_min_m < c.laser.range_max_m, "laser.range_min_m must be below laser.range_max_m");
  need(c.rig.steps >= 1, "rig.steps must be at least 1");
  need(c.flight.ground_height_m > c.laser.offset_m.z() || c.laser.offset_m.z() <= 0,
       "flight.ground_height_m must keep the laser (laser.offset_m z, below the hub) above the floor");
  need(c.imu.rate_hz > 0 && c.mag.sample_rate_hz > 0 && c.laser.rate_hz > 0, "rates must be positive");
}

}  // namespace flydar::sim
