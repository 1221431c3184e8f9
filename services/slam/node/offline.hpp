#pragma once
// Offline run of the SLAM core over a recorded log (CARMEN .clf / .clf.gz), at full speed.
// Shared by flydar-slam --input and the benchmark.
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
  std::uint64_t malformed_lines = 0;
  double data_duration_s = 0.0;          // last stamp - first stamp
  std::size_t scans_read = 0;
};

// progress(fraction of the input read, scans so far). Throws std::runtime_error if the input
// cannot be opened or has an unknown format. `slam` receives the scans and keeps the result.
OfflineResult run_offline(const std::string& input, Slam& slam,
                          const std::function<void(double, std::size_t)>& progress = {});

// Converts the trajectory of the core for write_tum().
std::vector<StampedPose2> to_stamped(const std::vector<TrajectoryPose>& poses);

}  // namespace flydar::slam
