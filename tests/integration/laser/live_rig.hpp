#pragma once
// End-to-end rig for the laser path, in real time on this host:
//
//   simulator core (hover, this process) --RPLIDAR bytes, 256000-baud pacing--> pseudo-terminal
//     --> flydar-laser-gateway (child) --flydar/laser--> flydar-scan-assembler (child) --flydar/scan--> here
//   simulator truth --rate ticks (ideal, 200 Hz) on flydar/rate--> flydar-scan-assembler
//
// The scans that come back are compared with the truth of every laser sample (eval_scan metrics);
// the children's CPU time is read from /proc. The spin-up is shortened so revolutions come early.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "flydar/eval_scan/metrics.hpp"
#include "flydar/scan_assembler/types.hpp"

namespace flydar::laser_e2e {

struct RigResult {
  std::vector<scan::Scan> scans;            // as received on flydar/scan
  std::unique_ptr<eval_scan::TruthIndex> truth;
  double declination_rad = 0.0;
  std::vector<std::int64_t> axis_t_ns;      // spin-axis track (truth), for the metrics
  std::vector<double> axis_x_m, axis_y_m;
  double gateway_cpu_percent = 0.0;         // of one core, over the measuring window
  double assembler_cpu_percent = 0.0;
  double window_s = 0.0;
  int gateway_exit = -1, assembler_exit = -1;
  std::string gateway_log, assembler_log;
  std::uint64_t bytes_to_device = 0, bytes_from_device = 0;
};

// Runs the rig for `seconds` of real time (CPU measured over the last `seconds - warmup_s`).
RigResult run_rig(double seconds, double warmup_s);

// The spin axis at an instant, from the result's track.
void axis_at(const RigResult& r, std::int64_t t_ns, double& x, double& y);

}  // namespace flydar::laser_e2e
