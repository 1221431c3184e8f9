# flydar_common: time, configuration, logging, CLI, health counters, device I/O. No DDS: cores
# link this. flydar_dds (common/dds): participants, typed writers/readers, health publishing.
flydar_add_library(flydar_common
  SOURCES
    src/time.cpp src/config.cpp src/log.cpp src/cli.cpp src/shutdown.cpp src/health.cpp
    src/progress.cpp
    src/io/fd.cpp src/io/serial.cpp src/io/termios2.cpp src/io/udp.cpp src/io/device_url.cpp
  PUBLIC_DEPS yaml-cpp spdlog::spdlog CLI11::CLI11 Threads::Threads)

flydar_add_gtest(common
  SOURCES test/time_test.cpp test/config_test.cpp test/health_test.cpp test/io_test.cpp
          test/frames_test.cpp
  DEPS flydar_common)

# Sub-libraries, each in its own folder: dds (Fast DDS wrappers), map, mcap, plot, ...
file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child IN LISTS children)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
