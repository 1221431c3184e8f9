# flydar-sim: a simulated Flydar emitting real device streams (MAVLink, RPLIDAR), DDS samples,
# files and truth. core/: the library flydar_sim_core; app/: the executable.
add_subdirectory(core)
add_subdirectory(app)
