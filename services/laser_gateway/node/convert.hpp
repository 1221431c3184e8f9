#pragma once
// Core batch -> flydar/laser message (pure).
#include "Laser.h"
#include "flydar/laser_gateway/sample_stamper.hpp"

namespace flydar::laser {

msg::RangeBatch to_msg(const LaserBatch& batch, float range_min_m, float range_max_m);

}  // namespace flydar::laser
