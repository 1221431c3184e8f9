#include "flydar/scan_assembler/config.hpp"

#include "flydar/common/frames.hpp"

namespace flydar::scan {

const char* angle_mode_name(AngleMode mode) { return mode == AngleMode::Paper ? "paper" : "per_sample"; }

void load_assembler_config(ConfigMap& map, AssemblerConfig& c) {
  map.get_enum("angle_mode", c.angle_mode, {{"per_sample", AngleMode::PerSample}, {"paper", AngleMode::Paper}});
  map.get("mount_yaw_rad", c.mount_yaw_rad, -kTwoPi, kTwoPi);
  map.get("mount_x_m", c.mount_x_m, -5.0, 5.0);
  map.get("mount_y_m", c.mount_y_m, -5.0, 5.0);
  map.get("range_min_m", c.range_min_m, 0.0f, 100.0f);
  map.get("range_max_m", c.range_max_m, 0.0f, 1000.0f);
  if (c.range_max_m <= c.range_min_m) map.fail("range_max_m", "must be larger than range_min_m");
  map.get("rate_wait_s", c.rate_wait_s, 0.0, 10.0);
  map.get("max_extrapolation_s", c.max_extrapolation_s, 0.0, 1.0);
  map.get("max_rate_gap_s", c.max_rate_gap_s, 0.001, 10.0);
  map.get("rate_history_s", c.rate_history_s, 0.1, 60.0);
  map.get("require_tracking", c.require_tracking);
  map.get("min_rate_hz", c.min_rate_hz, 0.1, 100.0);
  map.get("max_laser_gap_s", c.max_laser_gap_s, 0.0001, 10.0);
  map.finish();
}

}  // namespace flydar::scan
