#pragma once
// Live mode of flydar-slam (DDS): flydar/scan in, flydar/pose and flydar/map out.
#include "flydar/common/cli.hpp"
#include "flydar/slam/config.hpp"

namespace flydar::slam {

// Runs until SIGINT/SIGTERM; returns the exit code.
int run_live(const SlamConfig& config, const cli::CommonOptions& common);

}  // namespace flydar::slam
