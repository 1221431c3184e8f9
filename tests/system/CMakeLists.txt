# System tests: the onboard and ground workloads in two network namespaces joined by a veth pair
# (two_hosts.hpp). Need root; skipped with a printed reason otherwise. Label: system.
flydar_add_library(flydar_two_hosts SOURCES two_hosts.cpp INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC_DEPS flydar_test_support)
flydar_add_gtest(system_two_hosts
  SOURCES two_hosts_test.cpp
  DEPS flydar_two_hosts flydar_test_support
  LABELS system
  TIMEOUT 300
  SERIAL)
flydar_test_depends(test-system_two_hosts flydar-contract flydar-launch)
