# Core of the IMU gateway: MAVLink framing and decoding, tlog records, IMU sample building.
# No DDS here (the node converts to flydar::msg).
flydar_add_library(flydar_imu_gateway_core
  SOURCES src/frame.cpp src/messages.cpp src/parser.cpp src/tlog.cpp src/sample_builder.cpp src/config.cpp
  PUBLIC_DEPS flydar_common)

flydar_add_gtest(imu_gateway_core
  SOURCES src/parser_test.cpp src/messages_test.cpp src/tlog_test.cpp src/sample_builder_test.cpp
  DEPS flydar_imu_gateway_core)
