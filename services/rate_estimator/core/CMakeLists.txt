# Core of the rate estimator: the paper's EKF and the project's own estimator behind one
# interface, the fixed-tick driver, configuration. No DDS here.
set(flydar_rate_estimator_sources
    src/types.cpp src/estimator.cpp src/paper_ekf.cpp src/revolution_mean.cpp src/iron_calibration.cpp src/mag_timing.cpp
    src/centripetal.cpp src/timing_calibrator.cpp src/quadrature_tracker.cpp src/tick_driver.cpp)
flydar_add_library(flydar_rate_estimator_core
  SOURCES ${flydar_rate_estimator_sources} src/config.cpp src/isa.cpp
  PUBLIC_DEPS flydar_common
  PRIVATE_DEPS Eigen3::Eigen)

# The estimators' instruction set. x86-64-v3 (AVX2, FMA, BMI2; Haswell and later, Zen) makes an
# update 0.81x the time (Eigen's 4-wide fused multiply-adds; bench-rate-throughput, README
# "Throughput"); the estimates are the same to the printed digits. "auto" uses it when the compiler
# accepts it and the build machine's CPU has it, so binaries built here run here; build with
# "baseline" for binaries that must run on older CPUs (make_estimator refuses to start on a CPU
# that lacks what the build assumed: isa.cpp, always compiled for the baseline). config.cpp is
# compiled for the baseline too, so the check runs before any of the estimators' code.
set(FLYDAR_RATE_ISA "auto" CACHE STRING "Instruction set of the rate estimators: auto, x86-64-v3, baseline")
set_property(CACHE FLYDAR_RATE_ISA PROPERTY STRINGS auto x86-64-v3 baseline)
set(flydar_rate_isa baseline)
if(FLYDAR_RATE_ISA STREQUAL "x86-64-v3")
  set(flydar_rate_isa x86-64-v3)
elseif(FLYDAR_RATE_ISA STREQUAL "auto" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=x86-64-v3 FLYDAR_COMPILER_HAS_X86_64_V3)
  if(FLYDAR_COMPILER_HAS_X86_64_V3 AND NOT CMAKE_CROSSCOMPILING)
    try_run(flydar_cpu_v3_run flydar_cpu_v3_compiled
      ${CMAKE_CURRENT_BINARY_DIR}/cpu_check ${CMAKE_CURRENT_SOURCE_DIR}/cmake/cpu_has_x86_64_v3.cpp
      CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${CMAKE_CURRENT_SOURCE_DIR}/src")
    if(flydar_cpu_v3_compiled AND flydar_cpu_v3_run EQUAL 0)
      set(flydar_rate_isa x86-64-v3)
    endif()
  endif()
elseif(NOT FLYDAR_RATE_ISA STREQUAL "baseline" AND NOT FLYDAR_RATE_ISA STREQUAL "auto")
  message(FATAL_ERROR "FLYDAR_RATE_ISA must be auto, x86-64-v3 or baseline, not '${FLYDAR_RATE_ISA}'")
endif()
message(STATUS "Rate estimators built for: ${flydar_rate_isa} (FLYDAR_RATE_ISA=${FLYDAR_RATE_ISA})")
target_compile_definitions(flydar_rate_estimator_core PRIVATE FLYDAR_RATE_ISA_NAME="${flydar_rate_isa}")
if(flydar_rate_isa STREQUAL "x86-64-v3")
  target_compile_definitions(flydar_rate_estimator_core PRIVATE FLYDAR_RATE_ISA_X86_64_V3)
  list(TRANSFORM flydar_rate_estimator_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
  set_source_files_properties(${flydar_rate_estimator_sources} PROPERTIES COMPILE_OPTIONS -march=x86-64-v3)
endif()

# Synthetic spinning-IMU signals for tests (and quick benchmarks).
flydar_add_library(flydar_rate_synthetic
  SOURCES testing/synthetic.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/testing
  PUBLIC_DEPS flydar_rate_estimator_core flydar_imu_gateway_core)

flydar_add_gtest(rate_estimator_core
  SOURCES src/mag_timing_test.cpp src/quadrature_tracker_test.cpp src/paper_ekf_test.cpp src/revolution_mean_test.cpp src/iron_calibration_test.cpp
          src/tick_driver_test.cpp src/timing_calibrator_test.cpp src/fast_math_test.cpp src/isa_test.cpp
  DEPS flydar_rate_estimator_core flydar_rate_synthetic)

# File formats of the offline estimator (MAVLink through the IMU gateway's core, IMU CSV, est.csv).
flydar_add_library(flydar_rate_estimator_io
  SOURCES io/src/csv.cpp io/src/imu_csv.cpp io/src/estimate_csv.cpp io/src/imu_file.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/io/include
  PUBLIC_DEPS flydar_rate_estimator_core flydar_imu_gateway_core)

flydar_add_gtest(rate_estimator_io
  SOURCES io/src/imu_file_test.cpp io/src/estimate_csv_test.cpp
  DEPS flydar_rate_estimator_io flydar_rate_synthetic)
