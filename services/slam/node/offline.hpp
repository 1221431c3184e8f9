#pragma once
// Offline run of the SLAM core over a recorded log, at full speed: a CARMEN log (.clf / .clf.gz,
// laser records with odometry) or an MCAP recording of flydar-record (.mcap: its flydar/scan
// PlanarScan samples, converted as the live node converts them). Shared by flydar-slam --input and
// the benchmarks.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "flydar/slam/slam.hpp"
#include "flydar/slam/tum.hpp"

namespace flydar::slam {

struct OfflineResult {
  std::vector<StampedPose2> trajectory;  // one pose per accepted scan, after the final optimisation
  SlamCounters counters;
  std::uint64_t malformed_lines = 0;     // CARMEN: lines skipped
  std::uint64_t undecodable_messages = 0;  // MCAP: flydar/scan messages that were not a PlanarScan
  std::uint64_t file_problems = 0;       // MCAP: damaged parts of the file the reader skipped
  double data_duration_s = 0.0;          // last stamp - first stamp
  std::size_t scans_read = 0;
};

// progress(fraction of the input read, scans so far). Throws std::runtime_error if the input
// cannot be opened, has an unknown format, or (MCAP) holds no flydar/scan channel of PlanarScan. `slam` receives the scans and keeps the result.
OfflineResult run_offline(const std::string& input, Slam& slam,
                          const std::function<void(double, std::size_t)>& progress = {});

// Converts the trajectory of the core for write_tum().
std::vector<StampedPose2> to_stamped(const std::vector<TrajectoryPose>& poses);

}  // namespace flydar::slam
