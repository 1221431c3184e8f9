# flydar-launch: runs a service set (deploy/sets/*.yaml). No DDS anywhere in here.
#   flydar_launch_core: set parsing, ${...} expansion, restart back-off (pure, unit-tested)
#   flydar_launch: the process supervisor (fork/exec, pipes, signals) on top of it
flydar_add_library(flydar_launch_core
  SOURCES src/expand.cpp src/restart.cpp src/service_set.cpp src/line_splitter.cpp
  PUBLIC_DEPS flydar_common)
flydar_add_library(flydar_launch SOURCES src/supervisor.cpp PUBLIC_DEPS flydar_launch_core)
flydar_add_executable(launch SOURCES main.cpp DEPS flydar_launch)

flydar_add_gtest(launch_core
  SOURCES src/expand_test.cpp src/restart_test.cpp src/service_set_test.cpp src/line_splitter_test.cpp
  DEPS flydar_launch_core)
flydar_add_gtest(launch_supervisor
  SOURCES src/supervisor_test.cpp
  DEPS flydar_launch
  TIMEOUT 60)
