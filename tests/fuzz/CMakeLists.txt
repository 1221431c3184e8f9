# Fuzz harnesses for every parser of untrusted input (see include/flydar/fuzz/targets.hpp).
#  - flydar_fuzz_targets: the harness functions (built with the tests and with FLYDAR_FUZZ).
#  - test-fuzz-corpus (unit): replays corpus/<target>/ and regressions/<target>/ through them.
#  - fuzz-<target> (only with -DFLYDAR_FUZZ=ON and clang): libFuzzer executables; tools/fuzz.sh
#    configures build-fuzz with the instrumentation and runs each for a bounded time.
if(NOT (FLYDAR_BUILD_TESTS OR FLYDAR_FUZZ))
  return()
endif()

flydar_add_library(flydar_fuzz_targets
  SOURCES src/targets.cpp src/mavlink_parser.cpp src/rplidar_parser.cpp src/carmen_reader.cpp
          src/mcap_reader.cpp src/config_loader.cpp ${PROJECT_SOURCE_DIR}/common/mcap/src/reader_fuzz.cpp
  PUBLIC_DEPS flydar_common
  PRIVATE_DEPS flydar_imu_gateway_core flydar_laser_gateway_core flydar_carmen flydar_mcap
               flydar_rate_estimator_core flydar_scan_assembler_core)
target_include_directories(flydar_fuzz_targets PRIVATE ${PROJECT_SOURCE_DIR}/common/mcap/src)

flydar_add_gtest(fuzz-corpus SOURCES src/corpus_test.cpp DEPS flydar_fuzz_targets)
if(TARGET test-fuzz-corpus)
  target_compile_definitions(test-fuzz-corpus PRIVATE FLYDAR_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(FLYDAR_FUZZ)
  foreach(t mavlink_parser rplidar_parser carmen_reader mcap_reader config_loader)
    string(REPLACE "_" "-" exe "fuzz-${t}")
    add_executable(${exe} src/fuzz_main.cpp)
    target_compile_definitions(${exe} PRIVATE FLYDAR_FUZZ_TARGET=${t})
    target_compile_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${exe} PRIVATE flydar_fuzz_targets)
  endforeach()
endif()

# Seed generator for corpus/mcap_reader (run by hand; see corpus/README.md).
if(FLYDAR_BUILD_TESTS)
  flydar_add_executable(fuzz-make-mcap-seeds SOURCES src/make_mcap_seeds.cpp DEPS flydar_mcap flydar_common)
  target_compile_definitions(flydar-fuzz-make-mcap-seeds PRIVATE FLYDAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
