# Offline runner (shared with the benchmark) and the flydar-slam executable.
flydar_add_library(flydar_slam_offline SOURCES offline.cpp mcap_scans.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_slam_core PRIVATE_DEPS flydar_carmen flydar_slam_convert flydar_mcap flydar_record_core)
flydar_add_library(flydar_slam_convert SOURCES convert.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_slam_core flydar_dds)
flydar_add_executable(slam SOURCES main.cpp live.cpp DEPS flydar_slam_offline flydar_slam_convert flydar_slam_eval flydar_dds flydar_common)
flydar_add_gtest(slam-convert SOURCES convert_test.cpp DEPS flydar_slam_convert)
flydar_add_gtest(slam-offline SOURCES offline_test.cpp DEPS flydar_slam_offline flydar_slam_eval flydar_carmen
  LABELS integration TIMEOUT 300)
flydar_add_gtest(slam-mcap SOURCES mcap_scans_test.cpp DEPS flydar_slam_offline flydar_slam_convert flydar_record_core)
# flydar-slam as a process on DDS, fed simulated scans (needs tools/sim through flydar_slam_sim).
if(EXISTS ${PROJECT_SOURCE_DIR}/tools/sim/core/CMakeLists.txt)
  flydar_add_gtest(slam-live SOURCES live_test.cpp DEPS flydar_slam_sim flydar_dds flydar_msgs flydar_test_support
    LABELS integration TIMEOUT 90)
  flydar_test_depends(test-slam-live flydar-slam)
endif()
