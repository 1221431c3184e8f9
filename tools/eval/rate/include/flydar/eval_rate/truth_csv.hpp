#pragma once
// Reads rate truth as the simulator writes it (flydar-sim --truth DIR: rate.csv with
// t_ns,rate_rad_s,rate_hz,heading_rad,rate_command_hz,throttle). Columns by name; t_s instead of
// t_ns and rate_rad_s instead of rate_hz are accepted. Throws std::runtime_error naming the
// file and the missing column.
#include <string>

#include "flydar/eval_rate/metrics.hpp"

namespace flydar::eval {

TruthSeries read_truth_csv(const std::string& path);

}  // namespace flydar::eval
