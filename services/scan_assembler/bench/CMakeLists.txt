# bench-scan_assembler: CPU cost of the gateway and assembler cores at the laser's rate.
flydar_add_bench(scan_assembler SOURCES throughput.cpp
  DEPS flydar_scan_assembler_core flydar_scan_testing flydar_laser_gateway_core flydar_laser_testing)
