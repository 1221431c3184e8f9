# flydar-scan-assembler: flydar/laser + flydar/rate -> flydar/scan (one PlanarScan per revolution).
add_subdirectory(core)
add_subdirectory(pcl)
add_subdirectory(node)
add_subdirectory(bench)
