#pragma once
// One offline run of the laser path on the simulator, at full speed: the simulated flight feeds
//  - the rate estimator core (or ideal ticks from truth) -> rate ticks,
//  - the laser either as the RPLIDAR byte stream through the simulated device, a 256000-baud line
//    and the gateway core (the live path), or as its samples directly,
//  - both angle modes of the scan assembler core side by side,
// and keeps the scans, the truth of every laser sample and the flight truth for the metrics.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "flydar/eval_scan/metrics.hpp"
#include "flydar/laser_gateway/gateway.hpp"
#include "flydar/scan_assembler/assembler.hpp"
#include "flydar/sim/recording.hpp"
#include "flydar/sim/simulation.hpp"

namespace flydar::eval_scan {

enum class RateSource { Own, Paper, Truth };
enum class LaserPath { Bytes, Samples };

struct RunOptions {
  std::string scenario = "hover";
  std::uint64_t seed = 1;
  double duration_s = 0.0;        // 0: the scenario's length
  RateSource rate = RateSource::Own;
  LaserPath laser = LaserPath::Bytes;
  double tick_hz = 200.0;         // rate estimator tick
  bool quiet = false;             // no progress bar
};

struct RunResult {
  std::shared_ptr<const sim::World> world;
  double declination_rad = 0.0;
  std::array<std::vector<scan::Scan>, 2> scans;  // [0] per_sample, [1] paper
  std::array<scan::AssemblerStats, 2> stats;
  std::unique_ptr<TruthIndex> truth;
  std::vector<sim::TruthState> flight;
  laser::GatewayStats gateway;
  std::vector<scan::RateSample> rate;   // every tick given to the assemblers
  std::uint64_t rate_ticks = 0;
  std::uint64_t rate_tracking = 0;
  double sim_seconds = 0.0;
};

RunResult run(const RunOptions& options);

const char* rate_source_name(RateSource r);

}  // namespace flydar::eval_scan
