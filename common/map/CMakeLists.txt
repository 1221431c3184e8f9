# flydar_map: occupancy grids in the ROS convention, map_server YAML + PGM/PNG load and save,
# 8-bit image I/O (PGM, PNG). No DDS: cores link this.
flydar_add_library(flydar_map
  SOURCES src/occupancy_map.cpp src/image_io.cpp src/map_io.cpp
  PUBLIC_DEPS flydar_common
  PRIVATE_DEPS PNG::PNG)

flydar_add_gtest(map
  SOURCES test/map_io_test.cpp test/image_io_test.cpp test/occupancy_map_test.cpp
  DEPS flydar_map)
