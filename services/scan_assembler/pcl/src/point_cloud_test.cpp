#include "flydar/scan_assembler/point_cloud.hpp"

#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

using namespace flydar::scan;

namespace {
Scan three_points() {
  Scan s;
  s.start_ns = 1'234'567'000;
  s.angles_rad = {0.0f, static_cast<float>(M_PI / 2), static_cast<float>(M_PI)};
  s.ranges_m = {2.0f, 0.0f, 3.0f};
  s.quality = {100, 0, 90};
  s.time_offsets_s = {0.0f, 0.001f, 0.002f};
  return s;
}
}  // namespace

TEST(PointCloud, ReturnsBecomeXYPointsAndNoReturnsAreLeftOut) {
  const auto cloud = to_point_cloud(three_points());
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_NEAR((*cloud)[0].x, 2.0f, 1e-6);
  EXPECT_NEAR((*cloud)[0].y, 0.0f, 1e-6);
  EXPECT_NEAR((*cloud)[1].x, -3.0f, 1e-6);
  EXPECT_NEAR((*cloud)[1].y, 0.0f, 1e-6);
  EXPECT_EQ((*cloud)[1].z, 0.0f);
  EXPECT_TRUE(cloud->is_dense);
  EXPECT_EQ(cloud->header.stamp, 1'234'567u);  // microseconds
}

TEST(PointCloud, KeptNoReturnsAreNaNAndTheCloudIsNotDense) {
  const auto cloud = to_point_cloud(three_points(), true);
  ASSERT_EQ(cloud->size(), 3u);
  EXPECT_TRUE(std::isnan((*cloud)[1].x));
  EXPECT_FALSE(cloud->is_dense);
  EXPECT_EQ(cloud->width, 3u);
  EXPECT_EQ(cloud->height, 1u);
}
