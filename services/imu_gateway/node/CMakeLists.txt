# flydar-imu-gateway: the node.
flydar_add_library(flydar_imu_gateway_convert SOURCES convert.cpp batcher.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_imu_gateway_core flydar_msgs flydar_dds)
flydar_add_executable(imu-gateway SOURCES main.cpp sources.cpp udp_batch.cpp
  DEPS flydar_imu_gateway_convert flydar_imu_gateway_core flydar_dds flydar_common)
flydar_add_gtest(imu_gateway_node SOURCES convert_test.cpp config_test.cpp batcher_test.cpp udp_batch.cpp udp_batch_test.cpp
  DEPS flydar_imu_gateway_convert flydar_imu_gateway_core flydar_common)
