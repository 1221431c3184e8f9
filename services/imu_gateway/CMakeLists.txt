# flydar-imu-gateway: MAVLink (v1/v2) from PX4 over serial, UDP or a recording -> flydar/imu.
add_subdirectory(core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
