# Core: heading track, revolution cutter, scan geometry, assembler. No DDS, no PCL.
flydar_add_library(flydar_scan_assembler_core
  SOURCES src/config.cpp src/heading_track.cpp src/revolution_cutter.cpp src/scan_geometry.cpp src/assembler.cpp
  PUBLIC_DEPS flydar_common)

if(FLYDAR_BUILD_TESTS OR FLYDAR_BUILD_BENCH)
  # Test support: synthetic spin profiles, ideal rate ticks and laser blocks (header-only).
  add_library(flydar_scan_testing INTERFACE)
  target_include_directories(flydar_scan_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
  target_link_libraries(flydar_scan_testing INTERFACE flydar_scan_assembler_core)
endif()

flydar_add_gtest(scan_assembler_core
  SOURCES src/heading_track_test.cpp src/revolution_cutter_test.cpp src/scan_geometry_test.cpp
          src/assembler_test.cpp src/config_test.cpp
  DEPS flydar_scan_assembler_core flydar_scan_testing)
