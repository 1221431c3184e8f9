#pragma once
// A planar scan as a PCL point cloud (for PCL-based consumers, e.g. a SLAM core's matcher).
// PCL headers are heavy: only pcl/src/point_cloud.cpp includes them; this header forward-declares.
#include <memory>

#include "flydar/scan_assembler/types.hpp"

namespace pcl {
struct PointXYZ;
template <typename PointT>
class PointCloud;
}  // namespace pcl

namespace flydar::scan {

// Points (x east, y north, z = 0) in the scan frame, m, about the spin axis. No-return points
// (range 0 or quality 0) are left out, or with keep_no_return written as NaN points in an
// organised 1 x N cloud marked not dense (PCL's convention for invalid points).
std::shared_ptr<pcl::PointCloud<pcl::PointXYZ>> to_point_cloud(const Scan& scan, bool keep_no_return = false);

}  // namespace flydar::scan
