#pragma once
// The rate stream of the offline simulator pipelines (flydar-eval-scan, bench-slam-flight): the
// rate estimator core configured for the simulator's IMU, and ideal ticks from truth in the core's
// output type. One place, so both pipelines feed the scan assembler the same way.
#include <cstdint>

#include "flydar/rate_estimator/config.hpp"
#include "flydar/rate_estimator/types.hpp"
#include "flydar/sim/config.hpp"

namespace flydar::eval_scan {

// The estimator as the simulated set runs it (deploy/sets/sim/rate_estimator.yaml): the shipped
// defaults plus how the simulator averages its gyro (own.gyro_sample_hz = its raw sample rate).
rate::RateEstimatorConfig estimator_config_for(const sim::SimConfig& sim, rate::Method method, double tick_hz);

// One ideal tick (IdealTicks::add's emit arguments) as a tracking RateOutput with a valid heading.
rate::RateOutput ideal_rate_output(std::int64_t t_ns, double rate_rad_s, double heading_rad);

}  // namespace flydar::eval_scan
