# Load: bench-soak (the onboard set at 1 kHz IMU and 16,000 laser samples/s; 10 min by default,
# not run by CTest in full), its 20 s version in CTest (load-soak-short, integration), and the
# process test of the batched IMU path the onboard set runs (load-imu-batch).

# The batched IMU path between real processes (gateway -> both topics; estimator: same ticks).
flydar_add_gtest(load-imu-batch SOURCES src/imu_batch_test.cpp
  DEPS flydar_dds flydar_msgs flydar_imu_gateway_core flydar_test_support flydar_common LABELS integration TIMEOUT 120)
foreach(e flydar-imu-gateway flydar-rate-estimator)
  if(TARGET test-load-imu-batch AND TARGET ${e})
    add_dependencies(test-load-imu-batch ${e})
  endif()
endforeach()
# kill -9 of the gateway and the estimator under the onboard settings (batches every 20 ms).
flydar_add_gtest(load-imu-batch-kill SOURCES src/imu_batch_kill_test.cpp src/batch_monitor.cpp
  DEPS flydar_fault_live flydar_dds flydar_msgs LABELS integration TIMEOUT 120 SERIAL)
foreach(e flydar-launch flydar-sim flydar-imu-gateway flydar-laser-gateway flydar-rate-estimator flydar-scan-assembler)
  if(TARGET test-load-imu-batch-kill AND TARGET ${e})
    add_dependencies(test-load-imu-batch-kill ${e})
  endif()
endforeach()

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
  # CPU here is a regression guard (50%), not the 10% target: the set meets < 10% on the shared
  # development machine (tests/load/README.md), but CI runs ctest -j2 on a loaded 2-core machine,
  # where wake-ups cost more; loss and memory limits are the real ones.
  set(soak_limits --max-cpu-percent 50)
  set(soak_timeout 120)
  if(FLYDAR_SANITIZE)
    # Under ASan every process carries shadow memory and a quarantine of freed blocks (up to
    # 256 MB) and runs 2-4x slower: RSS and CPU say nothing about the real services there. The
    # sanitized run (tools/test.sh asan stage) keeps the loss checks, with limits only a runaway
    # trips; the real limits hold in the optimised build (tools/test.sh main stage; bench-soak).
    set(soak_limits --max-cpu-percent 400 --max-rss-mb 1024)
    set(soak_timeout 360)
  endif()
  add_test(NAME load-soak-short COMMAND bench-soak --duration-s 20 --warmup-s 5 --quiet ${soak_limits}
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(load-soak-short PROPERTIES LABELS integration TIMEOUT ${soak_timeout} RUN_SERIAL TRUE)
endif()
