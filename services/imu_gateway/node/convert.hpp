#pragma once
// Core -> message conversion of the IMU gateway node (pure function).
#include "Imu.h"
#include "flydar/imu_gateway/imu_sample.hpp"

namespace flydar::imu {

msg::ImuSample to_msg(const ImuSample& s);

}  // namespace flydar::imu
