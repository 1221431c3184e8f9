#pragma once
// Every parameter of a simulated Flydar flight: scenario, world, spin and flight, sensors.
// Defaults cite their source (datasheet, PX4 parameter or driver, the paper, or "assumed").
// The README of tools/sim has the same table.
//
//   SimConfig cfg = make_scenario("rig");          // scenario presets on top of the defaults
//   ConfigMap yaml = ConfigMap::load_file(path);    // then the user's YAML on top of the preset
//   load_sim_config(yaml, cfg);                     // (yaml.finish() rejects unknown keys)
//
// Frames: body FRD (x forward = laser beam, y right, z down); world = the map frame, ENU
// (x east, y geographic north, z up, metres). Magnetic north lies declination_deg east of the
// map's +y. Heading = compass heading of body +x from MAGNETIC north, clockwise seen from above.
#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "flydar/common/config.hpp"

namespace flydar::sim {

// Fixed default epoch for reproducible runs: 2024-01-01T00:00:00Z, ns.
constexpr std::int64_t kDefaultStartNs = 1'704'067'200'000'000'000LL;

enum class Scenario {
  Rig,     // ground rig: no translation, a staircase of rate steps (the paper's Fig. 6 experiment)
  Hover,   // spin-up, take-off, hover near 5.8 Hz with pilot-like throttle noise, descent, landing
  Survey,  // hover-rate spin while flying a path through the world (for SLAM)
  Custom   // rate command from a CSV profile, position from a CSV path (or fixed), at altitude
};
std::string_view scenario_name(Scenario s);

// Spin and flight (all scenarios).
struct FlightConfig {
  double rate_time_constant_s = 0.6;    // first-order rate response to the command (assumed: 1 m, 0.5 kg airframe)
  double hover_rate_hz = 5.8;           // paper III-C: fd ~ 5.8 Hz
  double climb_rate_delta_hz = 0.4;     // extra rate while climbing, less while descending (assumed)
  double rate_noise_rms_hz = 0.08;      // pilot-like throttle noise on the rate command, rms (assumed)
  double rate_noise_time_s = 2.0;       // its time scale: sum of sinusoids with periods 0.5..4x this (assumed)
  double full_throttle_rate_hz = 8.2;   // throttle = (rate / this)^2, so hover ~ 0.5 (assumed)
  double idle_s = 1.0;                  // on the ground, motor off, before spin-up
  double spinup_s = 2.5;                // spin-up on the ground before lift-off
  double climb_s = 4.0;                 // take-off climb duration (peak climb rate 0.4 m/s)
  double altitude_m = 1.0;              // hover / survey hub height above the floor
  double ground_height_m = 0.15;        // hub height when landed (assumed: the laser hangs 6 cm below it)
  double hover_s = 45.0;                // hover scenario: time at altitude
  double descent_s = 4.0;               // descent duration
  double spindown_s = 4.0;              // on the ground after landing, motor off
  double drift_rms_m = 0.15;            // hover: horizontal position wander, rms per axis (assumed)
  double drift_time_s = 6.0;            // its time scale (assumed)
  double tilt_rms_deg = 1.5;            // spin-axis tilt wobble, rms per axis (assumed)
  double tilt_time_s = 1.0;             // its time scale (assumed)
  double max_speed_m_s = 0.5;           // paths faster than this are rejected (issue 3)
  double path_clearance_m = 0.6;        // flown positions must keep this from walls (paper: 1 m wingspan, + 0.1 m)
  double start_x_m = kNaN;              // take-off point; NaN = the path's first point, else the world's centre
  double start_y_m = kNaN;
  double initial_heading_deg = kNaN;    // heading at t = 0; NaN = drawn from the seed
  std::string rate_csv;                 // custom rate command (t_s, rate_hz), absolute time; replaces the scenario's
  std::string path_csv;                 // path (t_s, x_m, y_m); survey: t = 0 at the end of the climb
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
};

// The rotating-rig staircase (scenario rig).
struct RigConfig {
  double first_hz = 3.0;     // issue 3: ~3 Hz ..
  double last_hz = 11.0;     // .. ~11 Hz (twice the 5.56 Hz gyro limit)
  int steps = 15;            // paper III-B: PWM 1170-1310 us at 10 us = 15 steps
  double step_s = 8.0;       // hold per step ("several seconds", assumed)
  double settle_s = 2.0;     // still before the first step
  double spindown_s = 4.0;   // command 0 after the last step
  double time_constant_s = 0.4;  // rig rate response (assumed: high-torque BLDC on a light rig)
  double tilt_rms_deg = 0.2;     // rig wobble (assumed)
  double height_m = 0.5;         // hub height of the rig above the floor (assumed)
};

// The Earth's field at the stated location.
struct EarthFieldConfig {
  std::string location = "SUTD, Singapore (1.34 N, 103.96 E)";  // the paper's lab
  double declination_deg = 0.1;     // east of geographic north (approx. WMM2020 for the location)
  double inclination_deg = -17.0;   // positive down (approx. WMM2020; the field points up here)
  double intensity_gauss = 0.417;   // total intensity (approx. WMM2020)
};

// The PX4 IMU stream (HIGHRES_IMU) and the autopilot's clock.
struct ImuConfig {
  double rate_hz = 200.0;            // HIGHRES_IMU stream rate (PX4 "mavlink stream -s HIGHRES_IMU -r 200"; PX4's onboard default is 50)
  double clock_drift_ppm = 20.0;     // autopilot crystal vs host clock (assumed, typical crystal tolerance)
  double boot_time_s = 30.0;         // autopilot uptime at the simulation start (time_usec offset)
  Eigen::Vector3d offset_m{0.03, 0.01, -0.02};  // IMU position from the spin axis, body FRD (assumed: FMU near the hub)
  double temperature_c = 35.0;       // board temperature (assumed)
  double baro_rate_hz = 20.0;        // abs_pressure / pressure_alt / temperature update rate (assumed)
  double baro_noise_hpa = 0.012;     // MS5611 datasheet, RMS at OSR 4096
};

enum class GyroOverRange {
  Clip,    // saturate at the full-scale range (and flag the axis), as most parts do
  Invert   // the 16-bit output wraps to the opposite sign beyond full scale (ICM-206xx-like polarity inversion)
};

struct GyroConfig {
  double range_dps = 2000.0;              // ICM-20608 / MPU-9250 FS_SEL = 3 (PX4 uses +-2000 deg/s)
  GyroOverRange over_range = GyroOverRange::Clip;
  double lsb_dps = 1.0 / 16.4;            // 16.4 LSB/(deg/s) at +-2000 deg/s (MPU-9250 datasheet)
  double noise_density_dps_rthz = 0.01;   // MPU-9250 datasheet: 0.01 deg/s/sqrt(Hz)
  double bias_sigma_dps = 0.1;            // residual bias after PX4 calibration, 1 sigma per axis (assumed)
  double bias_walk_dps_rts = 0.002;       // bias random walk, deg/s/sqrt(s) (assumed, consumer MEMS)
  double raw_rate_hz = 1000.0;            // raw samples averaged into each IMU sample (PX4 gyro at 1 kHz after FIFO averaging)
};

struct AccelConfig {
  double range_g = 16.0;                  // PX4 configures +-16 g (MPU-9250 AFS_SEL = 3)
  double lsb_g = 1.0 / 2048.0;            // 2048 LSB/g at +-16 g (MPU-9250 datasheet)
  double noise_density_ug_rthz = 300.0;   // MPU-9250 datasheet: 300 ug/sqrt(Hz)
  double bias_sigma_m_s2 = 0.05;          // residual bias after calibration (assumed)
};

struct MagConfig {
  double sample_rate_hz = 100.0;     // driver sample rate, 50..150 (AK8963 continuous mode 2 = 100 Hz; PX4 HMC5883 driver 150 Hz)
  double publish_max_hz = 0.0;       // PX4 SENS_MAG_RATE cap on publication; 0 = no cap (PX4's default is 15 Hz)
  double jitter_us = 100.0;          // sample instant jitter, uniform +- (PX4 work-queue scheduling, assumed)
  double latency_us = 500.0;         // measurement -> available to the IMU stream (conversion + bus read, assumed)
  double noise_gauss = 0.002;        // HMC5883L / HMC5983 datasheet noise floor: 2 milli-gauss
  double lsb_gauss = 1.0 / 1090.0;   // HMC5883L at +-1.3 Ga: 1090 LSB/Ga
  Eigen::Vector3d hard_iron_gauss{0.08, -0.05, 0.12};   // assumed (typical PX4 calibration offsets)
  std::vector<double> soft_iron{1.04, 0.02, 0.0, 0.02, 0.97, 0.01, 0.0, 0.01, 1.0};  // row-major 3x3 (assumed)
  Eigen::Vector3d interference_gauss{0.02, -0.015, 0.04};  // motor-current field at full throttle, body FRD (assumed)
};

enum class LaserAngleField {
  Fixed,    // the device's angle field is 0: the laser does not rotate relative to the body
  Heading   // the true beam compass heading (as a spinning lidar would report), for debugging
};

struct LaserConfig {
  bool enabled = true;
  double rate_hz = 16000.0;                 // paper III-A: RPLIDAR-A3 module, up to 16,000 samples/s
  double clock_drift_ppm = 50.0;            // sample clock vs host clock (assumed)
  Eigen::Vector3d offset_m{0.03, 0.02, 0.06};  // beam origin from the spin axis, body FRD (assumed: plate below the FMU)
  double yaw_deg = 0.0;                     // beam direction from body +x about body z (issue 3: along body x)
  double range_min_m = 0.2;                 // RPLIDAR A3 datasheet: 0.2 m
  double range_max_m = 25.0;                // RPLIDAR A3 datasheet: 25 m (white target)
  double noise_fraction = 0.005;            // range noise sigma as a fraction of range (A3 datasheet accuracy 1% <= 3 m, taken as 2 sigma)
  double noise_min_m = 0.005;               // range noise sigma floor (assumed)
  double dropout_probability = 0.005;       // random no-returns (assumed)
  double grazing_deg = 75.0;                // incidence beyond this (from the surface normal) ...
  double grazing_dropout_probability = 0.5; // ... loses the return this often (assumed)
  double far_fraction = 0.6;                // beyond far_fraction * range_max_m dropouts rise linearly ...
  double far_dropout_probability = 0.4;     // ... to this at range_max_m (assumed)
  double ceiling_m = 3.0;                   // height of the ceiling the tilted beam may hit (0 = none)
  LaserAngleField angle_field = LaserAngleField::Fixed;
};

struct SimConfig {
  Scenario scenario = Scenario::Survey;     // the default: survey in the lab world
  std::string world = "lab";                // a built-in name (lab, office) or a map_server YAML path
  std::uint64_t seed = 1;
  double duration_s = 0.0;                  // 0 = the scenario's own length
  std::int64_t start_ns = kDefaultStartNs;  // host-clock instant of t = 0 (live mode: host_now_ns())
  double truth_rate_hz = 0.0;               // TruthState rate; 0 = the IMU rate
  FlightConfig flight;
  RigConfig rig;
  EarthFieldConfig earth;
  ImuConfig imu;
  GyroConfig gyro;
  AccelConfig accel;
  MagConfig mag;
  LaserConfig laser;
};

// Defaults for a scenario by name: "rig", "hover", "survey" or "custom" (rig: no translation,
// small wobble, rig time constant). std::invalid_argument for another name.
SimConfig make_scenario(std::string_view name);
// Parses a scenario name; false if unknown.
bool parse_scenario(std::string_view name, Scenario& out);

// Overlays every key present in `yaml` on `config` (sections: flight, rig, earth, imu, gyro,
// accel, mag, laser; top level: scenario, world, seed, duration_s, start_ns, truth_rate_hz).
// Relative paths (world, rate_csv, path_csv) are resolved against the YAML file's folder.
// Wrong types and out-of-range values throw ConfigError; call yaml.finish() afterwards to reject
// unknown keys. The `scenario` key, if present, must be applied first with make_scenario: use
// load_sim_config_file for the whole sequence.
void load_sim_config(ConfigMap& yaml, SimConfig& config);
// make_scenario(yaml's scenario or `scenario_override`) + load_sim_config + finish.
SimConfig load_sim_config_file(const std::string& yaml_path, std::string_view scenario_override = "");
// The preset for a YAML file: make_scenario(scenario_override, else the file's `scenario`, else
// survey). Use it before load_sim_config when the file has other sections too (the executable's).
SimConfig scenario_preset(ConfigMap& yaml, std::string_view scenario_override = "");
// The whole configuration as commented YAML (every key, its value and its source); loading it
// back gives the same configuration.
std::string dump_sim_config(const SimConfig& config);

// Checks cross-field consistency (rates, ranges, matrix size); std::invalid_argument naming the field.
void validate(const SimConfig& config);

}  // namespace flydar::sim
