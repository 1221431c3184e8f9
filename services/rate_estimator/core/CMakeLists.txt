# Core of the rate estimator: the paper's EKF and the project's own estimator behind one
# interface, the fixed-tick driver, configuration. No DDS here.
flydar_add_library(flydar_rate_estimator_core
  SOURCES src/types.cpp src/estimator.cpp src/paper_ekf.cpp src/revolution_mean.cpp src/iron_calibration.cpp src/mag_timing.cpp
          src/centripetal.cpp src/timing_calibrator.cpp src/quadrature_tracker.cpp src/tick_driver.cpp src/config.cpp
  PUBLIC_DEPS flydar_common
  PRIVATE_DEPS Eigen3::Eigen)

# Synthetic spinning-IMU signals for tests (and quick benchmarks).
flydar_add_library(flydar_rate_synthetic
  SOURCES testing/synthetic.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/testing
  PUBLIC_DEPS flydar_rate_estimator_core flydar_imu_gateway_core)

flydar_add_gtest(rate_estimator_core
  SOURCES src/mag_timing_test.cpp src/quadrature_tracker_test.cpp src/paper_ekf_test.cpp src/revolution_mean_test.cpp src/iron_calibration_test.cpp
          src/tick_driver_test.cpp src/timing_calibrator_test.cpp src/fast_math_test.cpp
  DEPS flydar_rate_estimator_core flydar_rate_synthetic)

# File formats of the offline estimator (MAVLink through the IMU gateway's core, IMU CSV, est.csv).
flydar_add_library(flydar_rate_estimator_io
  SOURCES io/src/csv.cpp io/src/imu_csv.cpp io/src/estimate_csv.cpp io/src/imu_file.cpp
  INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/io/include
  PUBLIC_DEPS flydar_rate_estimator_core flydar_imu_gateway_core)

flydar_add_gtest(rate_estimator_io
  SOURCES io/src/imu_file_test.cpp io/src/estimate_csv_test.cpp
  DEPS flydar_rate_estimator_io flydar_rate_synthetic)
