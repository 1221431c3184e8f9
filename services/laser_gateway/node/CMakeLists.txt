# flydar-laser-gateway node: serial link, DDS publishing, health. No algorithm here.
flydar_add_library(flydar_laser_gateway_link SOURCES link.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_laser_gateway_core)
flydar_add_library(flydar_laser_gateway_convert SOURCES convert.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_laser_gateway_core flydar_dds)
flydar_add_executable(laser-gateway SOURCES main.cpp
  DEPS flydar_laser_gateway_link flydar_laser_gateway_convert flydar_dds)

flydar_add_gtest(laser_gateway_node SOURCES convert_test.cpp link_test.cpp
  DEPS flydar_laser_gateway_link flydar_laser_gateway_convert flydar_laser_testing
  LABELS integration TIMEOUT 120)
