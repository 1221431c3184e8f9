#pragma once
// flydar/rate, flydar/laser messages -> core inputs; core scans -> flydar/scan messages (pure).
#include "Laser.h"
#include "Rate.h"
#include "Scan.h"
#include "flydar/scan_assembler/types.hpp"

namespace flydar::scan {

RateSample from_msg(const msg::RateEstimate& m);
// The block refers to the message's storage: keep the message alive while the block is used.
LaserBlock from_msg(const msg::RangeBatch& m);
msg::PlanarScan to_msg(const Scan& scan, std::uint32_t seq);

}  // namespace flydar::scan
