# Offline runner (shared with the benchmark) and the flydar-slam executable.
flydar_add_library(flydar_slam_offline SOURCES offline.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_slam_core PRIVATE_DEPS flydar_carmen)
flydar_add_library(flydar_slam_convert SOURCES convert.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_slam_core flydar_dds)
flydar_add_executable(slam SOURCES main.cpp live.cpp DEPS flydar_slam_offline flydar_slam_convert flydar_dds flydar_common)
flydar_add_gtest(slam-convert SOURCES convert_test.cpp DEPS flydar_slam_convert)
flydar_add_gtest(slam-offline SOURCES offline_test.cpp DEPS flydar_slam_offline flydar_slam_eval flydar_carmen
  LABELS integration TIMEOUT 300)
