# Core: protocol, frame decoders, stream parser, device session, sample timing. No DDS.
flydar_add_library(flydar_laser_gateway_core
  SOURCES src/protocol.cpp src/frames.cpp src/response_parser.cpp src/client.cpp src/sample_stamper.cpp
          src/gateway.cpp
  PUBLIC_DEPS flydar_common)

if(FLYDAR_BUILD_TESTS OR FLYDAR_BUILD_BENCH)
  # Test support: frame encoders and an emulated device (tests and benchmarks only).
  flydar_add_library(flydar_laser_testing
    SOURCES testing/src/fake_rplidar.cpp testing/src/simulated_link.cpp
    INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/testing/include
    PUBLIC_DEPS flydar_laser_gateway_core)
endif()

flydar_add_gtest(laser_gateway_core
  SOURCES src/protocol_test.cpp src/frames_test.cpp src/response_parser_test.cpp src/client_test.cpp
          src/sample_stamper_test.cpp src/gateway_test.cpp
  DEPS flydar_laser_gateway_core flydar_laser_testing)
