#pragma once
// Benchmark inputs: the simulator's scenarios (rig, hover, survey) run through the real MAVLink
// framing and the IMU gateway's parser and sample builder, or (without the simulator) synthetic
// look-alikes. Each comes with its truth and the magnetometer figures the Cramér-Rao bound needs.
#include <string>
#include <vector>

#include "flydar/eval_rate/metrics.hpp"
#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate::bench {

struct ScenarioOptions {
  double mag_hz = 0;        // 0: the scenario's own
  double noise_scale = 1;   // multiplies the magnetometer noise
  std::uint64_t seed = 1;
  bool synthetic = false;   // force the synthetic look-alike even with the simulator
  double transport_s = 1e-3;  // simulator: autopilot -> gateway latency (the clock mapper cannot see it)
  double link_latency_s = 0;  // the gateway's configured link latency (clock.min_latency_s)
  // Simulator disturbances left out (diagnosis of the CRB ratio): the spin axis' tilt wobble, the
  // motor current's magnetic field, the throttle noise on the rate command.
  bool no_tilt = false, no_motor_field = false, no_rate_noise = false;
};

struct Scenario {
  std::string name;
  std::string source;                 // "simulator" or "synthetic"
  std::vector<ImuInput> samples;
  eval::TruthSeries truth;
  double mag_amplitude_g = 0, mag_noise_g = 0, mag_hz = 0;  // for the bound
  double gyro_limit_hz = 0;
  double gyro_sample_hz = 0;          // point samples averaged into each IMU gyro value (0: continuous)
};

bool have_simulator();
Scenario make_scenario(const std::string& name, const ScenarioOptions& options = {});

}  // namespace flydar::rate::bench
