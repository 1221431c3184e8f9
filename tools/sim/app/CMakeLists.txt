# flydar-sim: the executable (outputs: MAVLink, RPLIDAR pty/file, DDS, CSV, truth) around flydar_sim_core.
flydar_add_library(flydar_sim_app
  SOURCES app_config.cpp pty_link.cpp mavlink_output.cpp laser_output.cpp file_outputs.cpp convert.cpp dds_output.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_sim_core flydar_dds)
flydar_add_executable(sim SOURCES main.cpp DEPS flydar_sim_app)

flydar_add_gtest(sim_convert SOURCES convert_test.cpp DEPS flydar_sim_app)
