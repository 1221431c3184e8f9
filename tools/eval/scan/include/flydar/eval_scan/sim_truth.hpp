#pragma once
// Simulator laser sample -> the truth the metrics use (header-only: only users that link the
// simulator core include it).
#include "flydar/eval_scan/metrics.hpp"
#include "flydar/sim/types.hpp"

namespace flydar::eval_scan {

inline TruthSample truth_of(const sim::LaserSample& s) {
  TruthSample t;
  t.t_ns = s.t_ns;
  t.beam_angle_rad = s.beam_angle_rad;
  t.beam_heading_rad = s.beam_heading_rad;
  t.origin_x_m = s.origin_m.x();
  t.origin_y_m = s.origin_m.y();
  t.range_m = s.quality ? s.range_m : 0.0f;
  t.floor_or_ceiling = s.hit_floor_or_ceiling;
  return t;
}

}  // namespace flydar::eval_scan
