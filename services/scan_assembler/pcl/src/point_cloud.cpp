// The only translation unit of the scan assembler that includes PCL.
#include "flydar/scan_assembler/point_cloud.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

namespace flydar::scan {

std::shared_ptr<pcl::PointCloud<pcl::PointXYZ>> to_point_cloud(const Scan& scan, bool keep_no_return) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->points.reserve(scan.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  bool any_nan = false;
  for (std::size_t k = 0; k < scan.size(); ++k) {
    const float r = scan.ranges_m[k];
    if (r > 0.0f && scan.quality[k] > 0) {
      const float a = scan.angles_rad[k];
      cloud->points.emplace_back(r * std::cos(a), r * std::sin(a), 0.0f);
    } else if (keep_no_return) {
      cloud->points.emplace_back(nan, nan, nan);
      any_nan = true;
    }
  }
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->height = 1;
  cloud->is_dense = !any_nan;
  // The stamp PCL carries is in microseconds.
  cloud->header.stamp = static_cast<std::uint64_t>(scan.start_ns / 1000);
  return cloud;
}

}  // namespace flydar::scan
