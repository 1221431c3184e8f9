# Load: bench-soak (the onboard set at 1 kHz IMU and 16,000 laser samples/s; 10 min by default,
# not run by CTest in full) and its 20 s version in CTest (load-soak-short, integration).
if(NOT FLYDAR_BUILD_BENCH)
  return()
endif()
flydar_add_bench(soak SOURCES src/soak_main.cpp src/proc_stats.cpp src/batch_monitor.cpp
  DEPS flydar_fault_live flydar_dds flydar_msgs CLI11::CLI11)
foreach(e flydar-launch flydar-sim flydar-imu-gateway flydar-laser-gateway flydar-rate-estimator flydar-scan-assembler)
  if(TARGET ${e})
    add_dependencies(bench-soak ${e})
  endif()
endforeach()
if(FLYDAR_BUILD_TESTS)
  # CPU here is a regression guard (50%), not the 10% target, which the set does not meet yet at
  # 1 kHz IMU (see tests/load/README.md); loss and memory limits are the real ones.
  add_test(NAME load-soak-short COMMAND bench-soak --duration-s 20 --warmup-s 5 --quiet --max-cpu-percent 50
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(load-soak-short PROPERTIES LABELS integration TIMEOUT 120 RUN_SERIAL TRUE)
endif()
