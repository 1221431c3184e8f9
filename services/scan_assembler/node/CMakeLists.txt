# flydar-scan-assembler node: DDS in and out, health. No algorithm here.
flydar_add_library(flydar_scan_assembler_convert SOURCES convert.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_scan_assembler_core flydar_dds)
flydar_add_executable(scan-assembler SOURCES main.cpp DEPS flydar_scan_assembler_convert flydar_dds)
flydar_add_gtest(scan_assembler_node SOURCES convert_test.cpp DEPS flydar_scan_assembler_convert)
