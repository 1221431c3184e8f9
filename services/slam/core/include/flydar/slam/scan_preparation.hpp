#pragma once
// Turns a Scan into points: returns within [hit_range_min_m, min(hit_range_max_m, scan max)),
// no-return beams (range >= the scan's own maximum) as free-space rays cut to free_ray_length_m,
// and counts what it drops. Works for any beam count and non-uniform angles. The points keep their
// time offsets (when the scan has them) for the de-skew.
#include <cstdint>

#include "flydar/slam/config.hpp"
#include "flydar/slam/scan.hpp"

namespace flydar::slam {

struct PreparedScan {
  RangeData data;                // sensor frame, voxel filtered
  std::uint64_t non_finite = 0;  // NaN / inf ranges or angles
  std::uint64_t too_near = 0;
  std::uint64_t too_far = 0;     // returns beyond hit_range_max_m (below the sensor's max)
  std::uint64_t no_return = 0;   // at or beyond the sensor's max range
  std::uint64_t bad_time = 0;    // time offset not finite or beyond scan_time_offset_max_s
  double max_return_range_m = 0.0;
};

PreparedScan prepare_scan(const Scan& scan, const SlamConfig& config);

}  // namespace flydar::slam
