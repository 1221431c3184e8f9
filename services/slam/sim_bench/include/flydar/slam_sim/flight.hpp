#pragma once
// Simulated Flydar flights for the SLAM core, offline, in one process, deterministic from the seed.
//
// The simulator (tools/sim) flies a scenario in a world; its output takes the live system's
// message path without DDS: IMU samples as flydar/imu messages into the rate estimator core (or
// ideal ticks from the simulator's truth), its ticks as flydar/rate messages and the laser as
// flydar/laser batches into the scan assembler core, whose scans come out as flydar/scan
// messages (PlanarScan) — exactly what flydar-slam receives live. Every conversion is the one
// the nodes use (tools/sim/app/convert, services/*/node/convert), so nothing is re-implemented.
//
//   FlightOptions o{.world = "office"};
//   auto info = simulate_scans(o, [&](const msg::PlanarScan& s) { ... });   // streamed, nothing kept
//   FlightResult r = run_flight(o, slam_config);                            // the scans through the SLAM core
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "Scan.h"
#include "flydar/eval/slam/metrics.hpp"
#include "flydar/slam/config.hpp"
#include "flydar/slam/occupancy_map.hpp"
#include "flydar/slam/slam.hpp"
#include "flydar/sim/recording.hpp"

namespace flydar::slam_sim {

enum class RateSource {
  Estimator,  // the rate estimator core (its default configuration) on the simulated IMU
  Truth,      // ideal ticks: the simulator's true rate and heading
};
const char* rate_source_name(RateSource r);

// "lab,office" -> {"lab", "office"} (empty items dropped): the benches' comma-separated options.
std::vector<std::string> split_commas(const std::string& list);

struct FlightOptions {
  std::string world = "lab";       // lab | office | a map_server YAML
  std::string scenario = "survey";
  std::uint64_t seed = 1;
  double duration_s = 0.0;         // 0: the scenario's length
  RateSource rate = RateSource::Estimator;
  double tick_hz = 200.0;          // rate ticks (estimator or truth)
  bool laser_mount_from_sim = true;  // scan assembler mount offset/yaw from the simulated airframe
  bool quiet = true;               // no progress bar
};

struct FlightInfo {
  std::shared_ptr<const sim::World> world;
  double declination_rad = 0.0;   // magnetic north east of the map's +y
  double sim_seconds = 0.0;
  std::unique_ptr<sim::TruthTrack> truth;  // spin axis position and heading at any instant
  std::uint64_t scans = 0;
  std::uint64_t rate_ticks = 0, rate_tracking = 0;
  std::map<std::string, std::uint64_t> assembler_dropped;  // revolutions and samples not in a scan, by reason
};

// Runs the flight; on_scan gets every flydar/scan message in order. Throws std::invalid_argument /
// ConfigError for a bad scenario or world (as the simulator does).
FlightInfo simulate_scans(const FlightOptions& options, const std::function<void(const msg::PlanarScan&)>& on_scan);

// The truth of the spin axis at each stamp, in the magnetic ENU frame of the scans (yaw 0: the
// scan frame does not turn with the body).
std::vector<slam::StampedPose2> truth_at(const FlightInfo& info, const std::vector<slam::StampedPose2>& stamps);

struct FlightResult {
  FlightInfo info;
  std::uint64_t scans = 0;           // flydar/scan messages made
  slam::SlamCounters counters;
  std::vector<slam::StampedPose2> trajectory;  // after finish(), one per accepted scan (end_stamp)
  std::vector<slam::StampedPose2> truth;       // truth_at(trajectory)
  eval::slam::AteResult ate;                   // against the truth at each pose's stamp
  eval::slam::AteResult ate_mid;               // against the truth at the middle of each pose's scan
  double slam_cpu_s = 0.0;           // thread CPU time spent in the SLAM core (add_scan + finish)
  double total_cpu_s = 0.0;          // thread CPU time of the whole run (simulator included)
  std::size_t slam_memory_bytes = 0; // the core's own estimate after finish()
  slam::OccupancyMap map;
};

// The flight's scans through flydar::slam::Slam (PlanarScan -> Scan by the node's from_msg),
// then the absolute trajectory error against the simulator's truth.
FlightResult run_flight(const FlightOptions& options, const slam::SlamConfig& config);

// PNG: the SLAM map with its trajectory and the truth (aligned into the map by the ATE's motion).
void write_flight_png(const FlightResult& r, const std::string& path, const std::string& title);

}  // namespace flydar::slam_sim
