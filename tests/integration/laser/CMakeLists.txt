# The laser path end to end over a pty and DDS (needs the simulator core for the RPLIDAR device).
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/tools/sim/core/CMakeLists.txt)
  message(STATUS "tests/integration/laser needs tools/sim: not built")
  return()
endif()
flydar_add_library(flydar_laser_e2e_rig SOURCES live_rig.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_eval_scan flydar_sim_core flydar_dds flydar_test_support)
flydar_add_gtest(laser_e2e SOURCES laser_e2e_test.cpp DEPS flydar_laser_e2e_rig LABELS integration TIMEOUT 120 SERIAL)
if(TARGET test-laser_e2e)
  add_dependencies(test-laser_e2e flydar-laser-gateway flydar-scan-assembler)
endif()
flydar_add_bench(laser_nodes SOURCES cpu_bench.cpp DEPS flydar_laser_e2e_rig)
