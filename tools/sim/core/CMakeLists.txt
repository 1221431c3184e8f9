# flydar_sim_core: the simulated Flydar (world, spin and flight, sensor models, truth) and the
# device byte streams (MAVLink framing, RPLIDAR device protocol, serial pacing). No DDS, no I/O
# after loading, never reads a clock: benchmarks link it to generate data at full speed.
flydar_add_library(flydar_sim_core
  SOURCES
    src/config.cpp src/profiles.cpp src/world.cpp src/flight.cpp src/imu_model.cpp src/mag_model.cpp
    src/laser_model.cpp src/simulation.cpp src/recording.cpp src/mavlink.cpp src/rplidar.cpp src/pacing.cpp
  PUBLIC_DEPS flydar_common flydar_map Eigen3::Eigen)
target_compile_definitions(flydar_sim_core PRIVATE FLYDAR_SIM_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../worlds")

flydar_add_gtest(sim_core
  SOURCES
    test/raycast_test.cpp test/world_test.cpp test/profiles_test.cpp test/config_test.cpp test/flight_test.cpp
    test/gyro_test.cpp test/mag_test.cpp test/simulation_test.cpp test/mavlink_test.cpp test/rplidar_test.cpp
    test/pacing_test.cpp
  DEPS flydar_sim_core
  TIMEOUT 300)

flydar_add_bench(sim SOURCES bench/sim_bench.cpp DEPS flydar_sim_core)
