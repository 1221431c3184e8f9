#pragma once
// Message <-> core conversions of the rate estimator node (pure functions).
#include "Imu.h"
#include "Rate.h"
#include "flydar/rate_estimator/types.hpp"

namespace flydar::rate {

ImuInput from_msg(const msg::ImuSample& m);
msg::RateEstimate to_msg(const RateOutput& o, std::uint32_t seq);

}  // namespace flydar::rate
