#pragma once
// Contract samples (idl/, flydar::msg) -> the ground core's plain samples (flydar/ground/samples.hpp).
// Pure functions; values the core cannot represent (a grid wider than int) come out invalid so the
// core rejects and counts them.
#include "Health.h"
#include "Rate.h"
#include "Scan.h"
#include "Slam.h"
#include "Truth.h"
#include "flydar/ground/samples.hpp"

namespace flydar::ground {

RateSample from_msg(const msg::RateEstimate& m);
ScanSample from_msg(const msg::PlanarScan& m);
PoseSample from_msg(const msg::Pose2DStamped& m);
MapSample from_msg(const msg::OccupancyGrid& m);
HealthSample from_msg(const msg::Health& m);
TruthRateSample from_msg(const msg::TruthRate& m);
TruthPoseSample from_msg(const msg::TruthPose& m);

}  // namespace flydar::ground
