#pragma once
// The scan assembler's configuration (one struct, defaults that work; YAML keys of the same names).
#include <cstdint>

#include "flydar/common/config.hpp"
#include "flydar/scan_assembler/types.hpp"

namespace flydar::scan {

struct AssemblerConfig {
  AngleMode angle_mode = AngleMode::PerSample;
  // Laser mounting. The beam points at mount_yaw_rad from body +x, clockwise seen from above (as a
  // compass heading); the laser sits at (mount_x_m forward, mount_y_m right) from the spin axis.
  double mount_yaw_rad = 0.0;
  double mount_x_m = 0.0;
  double mount_y_m = 0.0;
  // Samples outside [range_min_m, range_max_m] are kept as no return (range 0, quality 0).
  float range_min_m = 0.15f;
  float range_max_m = 25.0f;
  // Robustness to the rate stream (all times in laser time; the core reads no clock):
  double rate_wait_s = 0.2;           // a laser sample waits at most this long for rate samples after it
  double max_extrapolation_s = 0.01;  // then it may use the newest rate sample up to this far ahead
  double max_rate_gap_s = 0.05;       // rate samples further apart are not interpolated across
  double rate_history_s = 2.0;        // rate history kept behind the newest rate sample
  bool require_tracking = true;       // only TRACKING rate samples with a valid heading are used
  // Revolutions:
  double min_rate_hz = 2.0;           // a revolution lasting longer than 1 / min_rate_hz is dropped
  double max_laser_gap_s = 0.02;      // a hole in the laser stream larger than this drops the revolution
};

// Reads the assembler's keys (flat; see scan_assembler.yaml) and calls map.finish().
void load_assembler_config(ConfigMap& map, AssemblerConfig& config);

}  // namespace flydar::scan
