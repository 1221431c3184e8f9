# Simulated Flydar flights through the SLAM core (flight.hpp), its benchmark and tests.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/tools/sim/core/CMakeLists.txt)
  message(STATUS "services/slam/sim_bench needs tools/sim: not built")
  return()
endif()
flydar_add_library(flydar_slam_sim SOURCES src/flight.cpp
  PUBLIC_DEPS flydar_slam_core flydar_slam_eval flydar_sim_core flydar_msgs
  PRIVATE_DEPS flydar_slam_offline flydar_slam_convert flydar_sim_app flydar_rate_estimator_convert
               flydar_rate_estimator_core flydar_scan_assembler_convert flydar_eval_scan flydar_eval_sim_rate flydar_plot)
# The nodes' conversions are included by path (every node folder has a convert.hpp).
target_include_directories(flydar_slam_sim PRIVATE ${PROJECT_SOURCE_DIR})

flydar_add_bench(slam-flight SOURCES src/slam_flight_bench.cpp DEPS flydar_slam_sim flydar_slam_core flydar_common)
flydar_add_gtest(slam-flight SOURCES src/flight_test.cpp
  DEPS flydar_slam_sim flydar_slam_offline flydar_slam_convert flydar_record_core flydar_test_support
  LABELS integration TIMEOUT 120)
flydar_test_depends(test-slam-flight flydar-slam)
flydar_add_bench(slam-normals SOURCES src/normals_bench.cpp DEPS flydar_slam_sim flydar_slam_convert flydar_slam_core flydar_common)
target_include_directories(bench-slam-normals PRIVATE ${PROJECT_SOURCE_DIR})
