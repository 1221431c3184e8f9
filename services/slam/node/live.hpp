#pragma once
// Live mode of flydar-slam (DDS): flydar/scan in, flydar/pose and flydar/map out.
#include <string>

#include "flydar/common/cli.hpp"
#include "flydar/slam/config.hpp"

namespace flydar::slam {

// Runs until SIGINT/SIGTERM; then writes the final map to `map_out` (PREFIX.pgm/.yaml/.png) and the
// trajectory after the final optimisation to `trajectory_out` (TUM), each if given. Returns the exit code.
int run_live(const SlamConfig& config, const cli::CommonOptions& common, const std::string& map_out,
             const std::string& trajectory_out);

}  // namespace flydar::slam
