# flydar_slam_core: the SLAM core (no DDS, deterministic, given the time).
flydar_add_library(flydar_slam_core
  SOURCES
    src/grid.cpp src/range_inserter.cpp src/point_filter.cpp src/scan_preparation.cpp
    src/correlative_matcher.cpp src/refine_matcher.cpp src/fast_matcher.cpp src/submaps.cpp
    src/local_tracker.cpp src/pose_graph_optimizer.cpp src/pose_graph.cpp src/occupancy_map.cpp
    src/slam.cpp src/deskew.cpp src/config.cpp src/tum.cpp src/map_io.cpp src/compact_grid.cpp
  PUBLIC_DEPS flydar_common Eigen3::Eigen
  PRIVATE_DEPS Ceres::ceres PNG::PNG PkgConfig::ZSTD)

flydar_add_gtest(slam-core
  SOURCES src/grid_test.cpp src/deskew_test.cpp src/matcher_test.cpp src/pose_graph_optimizer_test.cpp src/pose_graph_test.cpp src/slam_test.cpp
    src/compact_grid_test.cpp
  DEPS flydar_slam_core)
