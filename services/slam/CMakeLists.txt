# flydar-slam: 2D graph SLAM (core library, CARMEN reader, node, benchmark). See README.md.
find_package(Ceres 2.1 REQUIRED)
add_subdirectory(carmen)
add_subdirectory(core)
add_subdirectory(node)
add_subdirectory(bench)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim_bench/CMakeLists.txt)
  add_subdirectory(sim_bench)  # simulated flights through the SLAM core (bench-slam-flight, tests)
endif()
