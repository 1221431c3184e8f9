#pragma once
// Pure conversions between the contract (idl/Scan.idl, idl/Slam.idl) and the SLAM core's values.
#include "Scan.h"
#include "Slam.h"
#include "flydar/slam/occupancy_map.hpp"
#include "flydar/slam/slam.hpp"

namespace flydar::slam {

// PlanarScan -> Scan. The scan's stamp is its end_stamp (the stamp its pose carries). Samples with
// quality 0 or range 0 are no-returns: they become range_max (free space only, never hits). Point
// times (time_offsets_s, since start_stamp) become times relative to end_stamp.
Scan from_msg(const msg::PlanarScan& in);
msg::Pose2DStamped to_pose_msg(const ScanResult& result, std::int64_t stamp_ns, std::uint32_t seq,
                               std::uint32_t revolution);
msg::OccupancyGrid to_map_msg(const OccupancyMap& map, std::int64_t stamp_ns, std::uint32_t seq);

}  // namespace flydar::slam
