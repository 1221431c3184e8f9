# Fault tests: services killed, clocks jumping, disks filling up (see each test's header).
#  - flydar_fault_live: LiveSet (a running onboard set under flydar-launch with the simulator)
#    and TopicMonitor (counts, sequence gaps, resumption times); also used by tests/load.
if(NOT FLYDAR_BUILD_TESTS AND NOT FLYDAR_BUILD_BENCH)
  return()
endif()
flydar_add_library(flydar_fault_live SOURCES src/live_set.cpp
  PUBLIC_DEPS flydar_test_support flydar_common
  PRIVATE_DEPS flydar_dds flydar_msgs)

# Clock jumps with injected stamps (cores only: fast, deterministic).
flydar_add_gtest(fault-clock SOURCES src/clock_jump_test.cpp DEPS flydar_rate_synthetic LABELS unit)

# Processes: kill -9 under the launcher (integration, ~40 s).
flydar_add_gtest(fault-kill SOURCES src/kill_restart_test.cpp DEPS flydar_fault_live
  LABELS integration TIMEOUT 120 SERIAL)
# The laser pty closed and reopened under a running set (integration, ~30 s).
flydar_add_gtest(fault-unplug SOURCES src/laser_unplug_test.cpp DEPS flydar_fault_live
  LABELS integration TIMEOUT 120 SERIAL)
# Disk full under the recorder (system: needs root for a tmpfs mount; skipped with a reason otherwise).
flydar_add_gtest(fault-disk SOURCES src/disk_full_test.cpp DEPS flydar_test_support flydar_mcap
  LABELS system TIMEOUT 120 SERIAL)

set(fault_exes flydar-launch flydar-sim flydar-imu-gateway flydar-laser-gateway flydar-rate-estimator
    flydar-scan-assembler flydar-record)
foreach(t test-fault-kill test-fault-unplug test-fault-disk)
  if(TARGET ${t})
    foreach(e IN LISTS fault_exes)
      if(TARGET ${e})
        add_dependencies(${t} ${e})
      endif()
    endforeach()
  endif()
endforeach()
