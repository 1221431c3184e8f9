# flydar-laser-gateway: RPLIDAR protocol client -> flydar/laser (RangeBatch).
add_subdirectory(core)
add_subdirectory(node)
