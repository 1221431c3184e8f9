# flydar-rate-estimator: the node (live over DDS, or offline over a file).
flydar_add_library(flydar_rate_estimator_convert SOURCES convert.cpp imu_merge.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_rate_estimator_core flydar_msgs flydar_dds)
flydar_add_executable(rate-estimator SOURCES main.cpp
  DEPS flydar_rate_estimator_convert flydar_rate_estimator_io flydar_dds flydar_common)
flydar_add_gtest(rate_estimator_node SOURCES convert_test.cpp config_test.cpp imu_merge_test.cpp
  DEPS flydar_rate_estimator_convert flydar_rate_estimator_core)
