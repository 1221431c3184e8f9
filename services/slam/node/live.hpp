#pragma once
// Live mode of flydar-slam (DDS): flydar/scan in, flydar/pose and flydar/map out.
#include <string>

#include "flydar/common/cli.hpp"
#include "flydar/slam/config.hpp"

namespace flydar::slam {

// Runs until SIGINT/SIGTERM; writes the final map to `map_out` (PREFIX) if given. Returns the exit code.
int run_live(const SlamConfig& config, const cli::CommonOptions& common, const std::string& map_out);

}  // namespace flydar::slam
