#pragma once
// Input of the SLAM core: one planar scan with per-point angles (possibly non-uniform).
#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "flydar/slam/rigid2.hpp"

namespace flydar::slam {

using PointCloud = std::vector<Eigen::Vector2f>;

struct Scan {
  std::int64_t stamp_ns = 0;           // measurement time of the scan
  std::vector<float> ranges_m;         // one per beam, m from the sensor origin
  std::vector<float> angles_rad;       // beam direction in the scan frame, rad CCW (same size)
  float range_min_m = 0.0f;            // ranges below: invalid (dropped)
  float range_max_m = std::numeric_limits<float>::infinity();  // at or beyond: no return
  std::optional<Rigid2> odometry;      // odometry pose of the sensor at stamp_ns (T_odom_sensor)
  // Measurement time of each beam, s relative to stamp_ns (<= 0 when stamp_ns is the last beam),
  // each point in the sensor frame of its own time. Empty: the scan is instantaneous (CARMEN logs).
  // Given, the core moves the points into the sensor frame at stamp_ns (deskew.hpp).
  std::vector<float> time_offsets_s;
};

// A scan turned into points in the sensor frame: returns (hits) and no-return directions (unit
// vectors, for optional free-space marking).
struct RangeData {
  PointCloud returns;
  PointCloud misses;  // endpoints of no-return rays, already cut to the free-space length
  // Measurement time of each point, s relative to the scan's stamp: empty (instantaneous) or one
  // per point of `returns` / `misses`.
  std::vector<float> return_times_s;
  std::vector<float> miss_times_s;
};

}  // namespace flydar::slam
