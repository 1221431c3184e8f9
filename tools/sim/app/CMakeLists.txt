# flydar-sim: the executable (outputs: MAVLink, RPLIDAR pty/file, DDS, CSV, truth) around flydar_sim_core.
flydar_add_library(flydar_sim_app
  SOURCES app_config.cpp pty_link.cpp mavlink_output.cpp laser_output.cpp file_outputs.cpp convert.cpp dds_output.cpp picture_output.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_sim_core flydar_dds flydar_plot)
flydar_add_executable(sim SOURCES main.cpp DEPS flydar_sim_app)

flydar_add_gtest(sim_convert SOURCES convert_test.cpp DEPS flydar_sim_app)

# flydar-sim as a process (files, pty, UDP, DDS); needs the executable built.
flydar_add_gtest(sim_app SOURCES sim_app_test.cpp DEPS flydar_sim_app flydar_test_support
  LABELS integration TIMEOUT 180)
flydar_test_depends(test-sim_app flydar-sim)
